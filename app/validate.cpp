// `hvi validate piekutowski`: the validation tier (STYLE.md §6). Every scene of the Piekutowski
// target-thickness series (SPEC §3) runs through hvi::run, in parallel; the measurements (SPEC §4)
// are compared with experiment and with the published LS-DYNA FEM/DEM results
// (reference/piekutowski.json), and the verdicts go to a table, validation.json and validation.md.
// The series, its verdicts and its report are study/piekutowski_*; this is the command line.
#include "validate.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "atomic_write.hpp"
#include "cli_options.hpp"
#include "config_error.hpp"
#include "data_dirs.hpp"
#include "parallel_for.hpp"
#include "piekutowski_report.hpp"

namespace hvi::cli {

const char* const validate_help =
    "validate: runs every scene of configs/scenes/piekutowski/ (sorted by t/D) with the same --set\n"
    "overrides, N at a time (default: the number of hardware threads), each into DIR/<shot>/ (default\n"
    "DIR out/validate/piekutowski), and compares residual velocity, hole and debris-cloud diameters\n"
    "with experiment and LS-DYNA (reference/piekutowski.json; $HVI_REFERENCE_DIR overrides where it\n"
    "is looked for). Targets: residual within 2.0 percentage points, hole within 15 %, cloud within\n"
    "25 % where measured. Writes DIR/validation.json and DIR/validation.md; --json prints the former\n"
    "on stdout. Exit status: 0 every run finished (even if targets fail), 1 a run ended in error,\n"
    "2 bad input.\n";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hvi::study;

constexpr int exit_ok = 0, exit_run_error = 1, exit_bad_input = 2;

struct ValidateArgs {
  int jobs = 0;  // 0: hardware threads
  SeriesSetting setting;
  bool json = false;
};

ValidateArgs parse_args(const std::vector<std::string>& args) {
  ValidateArgs parsed;
  parsed.setting.out_dir = "out/validate/piekutowski";
  OptionCursor o(args, "validate");
  while (o.next()) {
    if (o.is("--set")) parsed.setting.overrides.push_back(o.value());
    else if (o.is("--out")) parsed.setting.out_dir = o.non_empty_value();
    else if (o.is("--jobs")) parsed.jobs = o.positive_int(4096, OptionCursor::Shown::quoted);
    else if (o.is_flag("--json")) parsed.json = true;
    else if (o.is_option()) o.unknown();
    else if (parsed.setting.series.empty()) parsed.setting.series = o.arg();
    else throw ConfigError(o.arg(), "unexpected argument (one series per call)");
  }
  const std::string& series = parsed.setting.series;
  if (series.empty()) throw ConfigError("SERIES", "missing (hvi validate piekutowski ...)");
  if (series != "piekutowski")
    throw ConfigError("SERIES", "unknown validation series \"" + series + "\" (known: piekutowski)");
  return parsed;
}

void progress_line(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

}  // namespace

int command_validate(const std::vector<std::string>& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
    std::cout << "usage: hvi validate piekutowski [--jobs N] [--out DIR] [--set key.path=value ...] [--json]\n\n"
              << validate_help;
    return exit_ok;
  }
  ValidateArgs parsed;
  std::vector<SeriesShot> shots;
  // Everything that can be bad input is checked here, before anything is written.
  try {
    parsed = parse_args(args);
    SeriesSetting& setting = parsed.setting;
    setting.scenes_dir = fs::path(config_dir()) / "scenes" / setting.series;
    setting.reference_file = reference_dir() / (setting.series + ".json");
    std::error_code exists_ec;
    if (!fs::exists(setting.reference_file, exists_ec))
      throw ConfigError(setting.reference_file.string(), "reference file not found (set HVI_REFERENCE_DIR)");
    shots = load_series_shots(setting.scenes_dir, setting.overrides, load_reference(setting.reference_file));
    for (SeriesShot& shot : shots) {
      shot.run.out_dir = fs::path(setting.out_dir) / shot.run.id;
      std::error_code ec;
      fs::create_directories(shot.run.out_dir, ec);
      if (ec) throw ConfigError("--out", "cannot create directory " + shot.run.out_dir.string() + ": " + ec.message());
    }
  } catch (const ConfigError& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  }
  const SeriesSetting& setting = parsed.setting;

  const int jobs = resolve_jobs(parsed.jobs, shots.size());
  std::fprintf(stderr, "validate %s: %zu shots on %d %s into %s\n", setting.series.c_str(), shots.size(), jobs,
               jobs == 1 ? "thread" : "threads", setting.out_dir.c_str());
  const double series_wall_s = run_series(shots, jobs, progress_line);

  std::vector<ShotVerdict> verdicts;
  for (const SeriesShot& shot : shots) verdicts.push_back(judge(shot));
  const SeriesSummary summary = summarize(shots, verdicts, series_wall_s, jobs);
  const Table results = results_table(shots, verdicts);
  const Table verdict = verdict_table(shots, verdicts);
  const Table momentum = momentum_table(shots, verdicts);
  const std::string errors = error_lines(shots);
  const json report = validation_json(setting, shots, verdicts, summary);
  const fs::path json_file = fs::path(setting.out_dir) / "validation.json";
  const fs::path md_file = fs::path(setting.out_dir) / "validation.md";

  try {
    write_atomically(json_file, report.dump(2) + "\n");
    write_atomically(md_file, validation_markdown(setting, results, verdict, momentum, summary, errors));
  } catch (const std::exception& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_run_error;
  }

  if (parsed.json) {
    std::cout << report.dump(2) << std::endl;
  } else {
    std::cout << results.text();
    if (!errors.empty()) std::cout << "\nruns in error (they fail every target):\n" << errors;
    std::cout << "\ntargets (reference rows); beats LS-DYNA cells read best (lin, nonlin):\n"
              << verdict.text() << "\n"
              << "where the momentum went: centre-of-mass velocity (com %), momentum lost by kind of contact "
                 "(% of impact), SPEC §4's residual and the leading material's velocity (front %, shown, not "
                 "judged):\n"
              << momentum.text() << "\n"
              << summary_lines(summary) << "written: " << json_file.string() << ", " << md_file.string() << "\n";
  }
  return summary.errors > 0 ? exit_run_error : exit_ok;
}

}  // namespace hvi::cli
