#pragma once
// `hvi validate SERIES`: runs a validation series of scenes against experiment (STYLE.md §6, the
// validation tier). The one series so far is the Piekutowski target-thickness study (SPEC §3):
// configs/scenes/piekutowski/*.json, compared with reference/piekutowski.json.
#include <string>
#include <vector>

namespace hvi::cli {

// `args` are the arguments after "validate". Exit status: 0 every run finished (targets may still
// fail), 1 a run ended in error, 2 bad input (nothing written).
int command_validate(const std::vector<std::string>& args);

// The paragraph `hvi help` and `hvi validate --help` print.
extern const char* const validate_help;

}  // namespace hvi::cli
