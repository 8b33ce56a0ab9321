#pragma once
// `hvi study convergence|sweep|critical|stability|report` (issue 6): error against run time and
// numerical stability. The studies themselves live in study/ (library hvi_study); this is the
// command line over them (docs/studies.md).
#include <string>
#include <vector>

namespace hvi::cli {

// `args` are the arguments after "study". Exit status: 0 every run ok (stability: every case
// passes), 1 a run ended in error (results are still written), 2 bad input (nothing written).
int command_study(const std::vector<std::string>& args);

// The paragraph `hvi help` and `hvi study --help` print.
extern const char* const study_help;

}  // namespace hvi::cli
