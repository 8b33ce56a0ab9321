#pragma once
// `hvi validate whipple [--jobs N] [--limit K] [--every M] [--set k=v ...] [--db FILE] [--out DIR]
// [--json]`: the real Whipple shots as the test of the classification (SPEC §6).
#include <string>
#include <vector>

namespace hvi::cli {

// Exit status: 0 every shot ran, 1 some run ended in error, 2 bad input.
int command_validate_whipple(const std::vector<std::string>& args);

extern const char* const validate_whipple_help;

}  // namespace hvi::cli
