#pragma once
// `hvi campaign CAMPAIGN.json [--db FILE] [--jobs N] [--set k=v ...] [--out DIR]` and
// `hvi ble [--db FILE] [--campaign ID] [--json] [--svg FILE]` (SPEC §8).
#include <string>
#include <vector>

namespace hvi::cli {

// `args` are the arguments after the command name. Exit status: see campaign_help.
int command_campaign(const std::vector<std::string>& args);
int command_ble(const std::vector<std::string>& args);

extern const char* const campaign_help;

}  // namespace hvi::cli
