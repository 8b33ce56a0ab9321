// `hvi validate whipple`: the real Whipple shots of reference/whipple_experiments_dev.csv run as
// scenes; each simulated outcome (failure, perforation or spall = P; no_failure = NP: SPEC §5, the
// experiments' ballistic limit is the threshold of rear-wall perforation or detached spall) is
// compared with the experiment and with the Christiansen
// equation's prediction for the same shot (SPEC §6: "the test of the classification"). The shots,
// their runs and the report are campaign/real_shots*; this is the command line.
#include "validate_whipple.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "atomic_write.hpp"
#include "cli_options.hpp"
#include "data_dirs.hpp"
#include "parallel_for.hpp"
#include "real_shots_report.hpp"
#include "real_shots_scan.hpp"
#include "scene_io.hpp"

namespace hvi::cli {

const char* const validate_whipple_help =
    "validate whipple: runs the real shots of reference/whipple_experiments_dev.csv (99 Whipple\n"
    "shots, Swift et al.) as scenes built from configs/scenes/whipple.json, N at a time (--jobs),\n"
    "optionally only the first K (--limit K) or every M-th (--every M), with --set overrides on every\n"
    "shot; runs are stored in and reused from --db FILE when given. Prints and writes DIR/whipple.json\n"
    "and DIR/whipple.md (default DIR out/validate/whipple): per shot the experiment, our outcome\n"
    "and the equation's, and the hit rates of both. --oblique runs the 24 oblique shots of\n"
    "reference/whipple_oblique_dev.csv (30-75 degrees) instead, in 3D (issue 15), beside the\n"
    "equation's obliquity form; a 3D shot at the validation's mesh takes an hour or more. --shot ID\n"
    "(again for more) runs only the shots of those IDs (shotID column), after --every and --limit.\n"
    "--transition-scan: each shot is also run at --scan-points N diameters (default 9) over\n"
    "d (1 ± --scan-half-width W %, default 20), everything else the shot's, and scored by P(fail) at\n"
    "its diameter from the logistic fit of those verdicts (right when on the experiment's side of\n"
    "1/2; the Brier score beside the equation's), with the single run's score on the same shots;\n"
    "DIR/whipple_scan.{md,json} (campaign/real_shots_scan.hpp). N times the runs.\n";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void progress_line(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

}  // namespace

int command_validate_whipple(const std::vector<std::string>& args) {
  int jobs = 0, limit = 0, every = 1;
  std::string out_dir = "out/validate/whipple", db;
  std::vector<std::string> overrides, shot_ids;
  bool as_json = false, oblique = false, scan = false;
  TransitionScanParams scan_params;
  std::vector<RealShot> shots, scan_shots;  // with --transition-scan: every variant, and the shots themselves
  json base;
  try {
    OptionCursor o(args, "validate whipple");
    while (o.next()) {
      if (o.is("--jobs")) jobs = o.positive_int(256);
      else if (o.is("--limit")) limit = o.positive_int(100000);
      else if (o.is("--every")) every = o.positive_int(100000);
      else if (o.is("--out")) out_dir = o.value();
      else if (o.is("--db")) db = o.value();
      else if (o.is("--set")) overrides.push_back(o.value());
      else if (o.is("--json")) as_json = true;
      else if (o.is("--oblique")) oblique = true;
      else if (o.is("--shot")) shot_ids.push_back(o.non_empty_value());
      else if (o.is_flag("--transition-scan")) scan = true;
      else if (o.is("--scan-points")) scan_params.points = o.integer_in(3, 101);
      else if (o.is("--scan-half-width")) scan_params.half_width_pct = o.positive_number(90);
      else o.unknown();
    }
    const fs::path csv = reference_dir() / (oblique ? "whipple_oblique_dev.csv" : "whipple_experiments_dev.csv");
    if (!fs::exists(csv)) throw ConfigError(csv.string(), "reference file not found (set HVI_REFERENCE_DIR)");
    shots = select_real_shots(load_real_shots(csv.string()), every, limit);
    if (!shot_ids.empty()) {
      std::vector<RealShot> chosen;
      for (const std::string& id : shot_ids) {
        const auto it = std::find_if(shots.begin(), shots.end(), [&](const RealShot& s) { return s.shot_id == id; });
        if (it == shots.end()) throw ConfigError("--shot", "no shot " + id + " in " + csv.filename().string());
        chosen.push_back(*it);
      }
      shots = std::move(chosen);
    }
    if (scan) {
      std::vector<RealShot> variants;
      for (const RealShot& s : shots)
        for (const RealShot& v : real_shot_scan_variants(s, scan_params)) variants.push_back(v);
      scan_shots = std::move(shots);
      shots = std::move(variants);
    }
    base = resolved_scene_json(config_dir() + "/scenes/whipple.json", overrides);
    // Every shot's scene is checked before anything runs: bad input writes nothing.
    for (const RealShot& s : shots) scene_from_json(real_shot_scene(base, s), "shot");
    fs::create_directories(out_dir);
  } catch (const std::exception& e) {  // a ConfigError, or the output folder could not be made
    std::cerr << "hvi: error: " << e.what() << "\n";
    return 2;
  }

  std::unique_ptr<RunStore> store;
  if (!db.empty()) store = std::make_unique<RunStore>(db);
  const int threads = resolve_jobs(jobs, shots.size());
  double wall_s = 0;
  const std::vector<RealShotResult> results = run_real_shots(shots, base, store.get(), threads, progress_line, wall_s);
  const std::string shots_file =
      oblique ? "reference/whipple_oblique_dev.csv (oblique shots, the angle from the plate normal beside each; run "
                "in 3D as half models, the equation in its obliquity form)"
              : development_shots_file;
  const RealShotsReport report = scan ? real_shots_scan_report(score_real_shot_scans(scan_shots, results, scan_params),
                                                               scan_params, wall_s, threads, overrides, shots_file)
                                      : real_shots_report(results, wall_s, threads, overrides, shots_file);
  const std::string stem = scan ? "whipple_scan" : "whipple";
  write_atomically(fs::path(out_dir) / (stem + ".json"), report.document.dump(2) + "\n");
  write_atomically(fs::path(out_dir) / (stem + ".md"), report.markdown);
  if (as_json) std::cout << report.document.dump(2) << std::endl;
  else std::cout << report.markdown;
  return report.errors == 0 ? 0 : 1;
}

}  // namespace hvi::cli
