// `hvi validate piekutowski`: the validation tier (STYLE.md §6). Every scene of the Piekutowski
// target-thickness series (SPEC §3) runs through hvi::run, in parallel; the measurements (SPEC §4)
// are compared with experiment and with the published LS-DYNA FEM/DEM results
// (reference/piekutowski.json), and the verdicts go to a table, validation.json and validation.md.
#include "validate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "output_files.hpp"
#include "parallel_for.hpp"
#include "piekutowski_reference.hpp"
#include "run_result_json.hpp"
#include "scene_io.hpp"
#include "solver.hpp"
#include "table.hpp"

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
using Clock = std::chrono::steady_clock;
// Shared with the studies (study/): reference data, tables, result files.
using study::find_reference;
using study::finite_or_null;
using study::format;
using study::load_reference;
using study::ReferenceMetric;
using study::reference_dir;
using study::ReferenceRow;
using study::Table;
using study::value_or_null;
using study::write_atomically;

constexpr int exit_ok = 0, exit_run_error = 1, exit_bad_input = 2;

// The targets, against experiment.
constexpr double residual_tolerance_pp = 2.0;   // percentage points of impact velocity
constexpr double hole_tolerance_pct = 15.0;     // % of the measured hole diameter
constexpr double cloud_tolerance_pct = 25.0;    // % of the measured cloud diameter

const char* const lsdyna_rule =
    "ours beats LS-DYNA on a metric when |ours - exp| < min(|lin - exp|, |nonlin - exp|) (the better of "
    "the two published LS-DYNA FEM/DEM models); beats_lin / beats_nonlin compare with each one alone";

struct ValidateArgs {
  std::string series;
  int jobs = 0;  // 0: hardware threads
  std::string out_dir = "out/validate/piekutowski";
  std::vector<std::string> overrides;
  bool json = false;
};

ValidateArgs parse_args(const std::vector<std::string>& args) {
  ValidateArgs parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&](const std::string& option) -> std::string {
      if (arg.size() > option.size() && arg.compare(0, option.size() + 1, option + "=") == 0)
        return arg.substr(option.size() + 1);  // --out=DIR
      if (i + 1 >= args.size()) throw ConfigError(option, "needs a value");
      return args[++i];
    };
    if (arg == "--set" || arg.rfind("--set=", 0) == 0) {
      parsed.overrides.push_back(value("--set"));
    } else if (arg == "--out" || arg.rfind("--out=", 0) == 0) {
      parsed.out_dir = value("--out");
      if (parsed.out_dir.empty()) throw ConfigError("--out", "must not be empty");
    } else if (arg == "--jobs" || arg.rfind("--jobs=", 0) == 0) {
      const std::string text = value("--jobs");
      char* end = nullptr;
      const long n = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || n < 1 || n > 4096)
        throw ConfigError("--jobs", "must be an integer in [1, 4096] (got \"" + text + "\")");
      parsed.jobs = static_cast<int>(n);
    } else if (arg == "--json") {
      parsed.json = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw ConfigError(arg, "unknown option for hvi validate");
    } else if (parsed.series.empty()) {
      parsed.series = arg;
    } else {
      throw ConfigError(arg, "unexpected argument (one series per call)");
    }
  }
  if (parsed.series.empty()) throw ConfigError("SERIES", "missing (hvi validate piekutowski ...)");
  if (parsed.series != "piekutowski")
    throw ConfigError("SERIES", "unknown validation series \"" + parsed.series + "\" (known: piekutowski)");
  return parsed;
}

// Where configs live (docs/scene-format.md): $HVI_CONFIG_DIR, else the source tree's configs/.
fs::path configs_dir() {
  const char* env = std::getenv("HVI_CONFIG_DIR");
  return env && *env ? fs::path(env) : fs::path(HVI_CONFIG_DIR);
}

// ---- reference data ---------------------------------------------------------------------------

// ---- shots ------------------------------------------------------------------------------------

struct Shot {
  std::string id;  // the scene file's stem: names its output directory even if --set renames scenes
  fs::path scene_file;
  json resolved;  // the scene as run, overrides applied
  Scene scene;
  double diameter_mm = 0, thickness_mm = 0, velocity_km_s = 0, t_over_d = 0;
  std::optional<ReferenceRow> reference;
  fs::path out_dir;
  RunResult result;
  double wall_s = 0;  // measured around hvi::run, so it counts a run that threw
};

const PartSpec* find_part(const Scene& scene, Shape shape) {
  for (const PartSpec& p : scene.parts)
    if (p.shape == shape) return &p;
  return nullptr;
}

// Loads every scene of the series with the overrides; any bad scene is bad input for the whole call.
std::vector<Shot> load_shots(const fs::path& dir, const std::vector<std::string>& overrides,
                             const std::vector<ReferenceRow>& reference) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError(dir.string(), "no such scene directory");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  if (files.empty()) throw ConfigError(dir.string(), "holds no scene (*.json)");
  std::sort(files.begin(), files.end());  // directory order is unspecified: the first bad file is fixed

  std::vector<Shot> shots;
  for (const fs::path& file : files) {
    Shot shot;
    shot.id = file.stem().string();
    shot.scene_file = file;
    try {
      shot.resolved = resolved_scene_json(file.string(), overrides);
      shot.scene = scene_from_json(shot.resolved, shot.id);
    } catch (const ConfigError& e) {
      // The same field in eight files: say which file.
      throw ConfigError(file.string() + (e.field.empty() ? "" : ": " + e.field), e.reason);
    }
    shot.scene.source_path = file.string();
    const PartSpec* projectile = find_part(shot.scene, Shape::sphere);
    const PartSpec* target = find_part(shot.scene, Shape::plate);
    if (!projectile || !target)
      throw ConfigError(file.string(), "a validation scene needs a projectile and a target");
    shot.diameter_mm = projectile->diameter * 1e3;
    shot.thickness_mm = target->thickness * 1e3;
    shot.velocity_km_s = std::hypot(projectile->velocity_r, projectile->velocity_z) * 1e-3;
    shot.t_over_d = shot.thickness_mm / shot.diameter_mm;
    shot.reference = find_reference(reference, shot.thickness_mm);
    shots.push_back(std::move(shot));
  }
  std::sort(shots.begin(), shots.end(), [](const Shot& a, const Shot& b) {
    return a.t_over_d != b.t_over_d ? a.t_over_d < b.t_over_d : a.id < b.id;
  });
  return shots;
}

// One run, as `hvi run --out <out>/<shot>` would leave it: scene.json, summary.json, run.h5.
void run_shot(Shot& shot) {
  const auto start = Clock::now();
  write_atomically(shot.out_dir / "scene.json", shot.resolved.dump(2) + "\n");
  RunOptions options;
  if (shot.scene.output.hdf5 || shot.scene.output.pictures) options.output_dir = shot.out_dir.string();
  shot.result = hvi::run(shot.scene, options);  // never throws: failures are results
  shot.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  write_atomically(shot.out_dir / "summary.json", to_json(shot.result).dump(2) + "\n");
}

// Every shot on `jobs` threads (study::parallel_for), progress as each ends; returns the wall time.
double run_all(std::vector<Shot>& shots, int jobs) {
  std::size_t done = 0;
  std::mutex report;
  return study::parallel_for(shots.size(), jobs, [&](std::size_t i) {
    Shot& shot = shots[i];
    try {
      run_shot(shot);
    } catch (const std::exception& e) {  // scene.json or summary.json could not be written
      shot.result.status = "error";
      shot.result.error = std::string("output: ") + e.what();
    }
    const std::lock_guard<std::mutex> lock(report);
    ++done;
    if (shot.result.status == "ok")
      std::fprintf(stderr, "[%zu/%zu] %s done in %.1f s\n", done, shots.size(), shot.id.c_str(), shot.wall_s);
    else
      std::fprintf(stderr, "[%zu/%zu] %s error after %.1f s: %s\n", done, shots.size(), shot.id.c_str(),
                   shot.wall_s, shot.result.error.c_str());
  });
}

// ---- comparison -------------------------------------------------------------------------------

// One metric of one shot against its reference. `error` is ours - exp in the metric's unit (pp) or
// in % of exp; `pass` and the beats are unset where there is nothing to compare with.
struct Comparison {
  std::optional<double> ours;
  ReferenceMetric ref;
  std::optional<double> error;
  std::optional<bool> pass, beats_best, beats_lin, beats_nonlin;
};

// A run that ended in error fails every target it has (its measurements are not trusted).
Comparison compare(bool run_ok, const std::optional<double>& measured, const std::optional<ReferenceMetric>& ref,
                   bool relative, double tolerance) {
  Comparison c;
  if (run_ok && measured && std::isfinite(*measured)) c.ours = measured;
  if (!ref) return c;
  c.ref = *ref;
  if (!ref->exp) return c;  // not measured in the experiment: no target
  const double exp = *ref->exp;
  if (!c.ours) {
    c.pass = c.beats_best = false;
    if (ref->lin) c.beats_lin = false;
    if (ref->nonlin) c.beats_nonlin = false;
    return c;
  }
  c.error = relative ? 100.0 * (*c.ours - exp) / exp : *c.ours - exp;
  c.pass = std::abs(*c.error) <= tolerance * (1 + 1e-12);
  const double ours_off = std::abs(*c.ours - exp);
  std::optional<double> best_off;
  if (ref->lin) {
    c.beats_lin = ours_off < std::abs(*ref->lin - exp);
    best_off = std::abs(*ref->lin - exp);
  }
  if (ref->nonlin) {
    c.beats_nonlin = ours_off < std::abs(*ref->nonlin - exp);
    best_off = std::min(best_off.value_or(INFINITY), std::abs(*ref->nonlin - exp));
  }
  if (best_off) c.beats_best = ours_off < *best_off;
  return c;
}

struct ShotVerdict {
  Comparison residual, hole, cloud;
};

ShotVerdict judge(const Shot& shot) {
  const bool ok = shot.result.status == "ok";
  const Measurements& m = shot.result.measurements;
  const auto metric = [&](ReferenceMetric ReferenceRow::*field) -> std::optional<ReferenceMetric> {
    if (!shot.reference) return std::nullopt;
    return (*shot.reference).*field;
  };
  return {compare(ok, m.residual_velocity_pct, metric(&ReferenceRow::residual_pct), false, residual_tolerance_pp),
          compare(ok, m.hole_diameter_mm, metric(&ReferenceRow::hole_mm), true, hole_tolerance_pct),
          compare(ok, m.cloud_diameter_mm, metric(&ReferenceRow::cloud_mm), true, cloud_tolerance_pct)};
}

// ---- formatting -------------------------------------------------------------------------------

std::string pass_text(const std::optional<bool>& pass) { return !pass ? "n/a" : *pass ? "PASS" : "FAIL"; }
std::string yes_no(const std::optional<bool>& b) { return !b ? "n/a" : *b ? "yes" : "no"; }

Table results_table(const std::vector<Shot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  t.header = {"shot",     "t/D",      "V km/s",   "resid %",  "exp",      "lin",     "nonlin",
              "err pp",   "hole mm",  "exp",      "err %",    "cloud mm", "exp",     "err %",
              "conv %",   "conv T %", "E err",    "status",   "wall s"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const Shot& s = shots[i];
    const ShotVerdict& v = verdicts[i];
    const Measurements& m = s.result.measurements;
    const bool ok = s.result.status == "ok";
    t.rows.push_back({s.id, format("%.3f", s.t_over_d), format("%.2f", s.velocity_km_s),
                      format("%.1f", v.residual.ours), format("%.1f", v.residual.ref.exp),
                      format("%.1f", v.residual.ref.lin), format("%.1f", v.residual.ref.nonlin),
                      format("%+.1f", v.residual.error), format("%.1f", v.hole.ours),
                      format("%.1f", v.hole.ref.exp), format("%+.0f", v.hole.error), format("%.1f", v.cloud.ours),
                      format("%.0f", v.cloud.ref.exp), format("%+.0f", v.cloud.error),
                      format("%.1f", ok ? m.converted_pct : std::nullopt),
                      format("%.1f", ok ? m.converted_by_temperature_pct : std::nullopt),
                      format("%.1e", std::optional<double>(s.result.energy_error)), s.result.status,
                      format("%.1f", s.wall_s)});
  }
  return t;
}

// Where the projectile's axial momentum went (RunResult::momentum_budget): its loss, % of the
// impact momentum, in all and by the kind of contact that took it. The residual velocity is
// 100 minus the loss, so this is the residual-velocity error taken apart.
struct MomentumLoss {
  std::optional<double> total, solid_contact, particle_face, particle_particle;
};

MomentumLoss projectile_momentum_loss(const Shot& shot) {
  MomentumLoss loss;
  if (shot.result.status != "ok") return loss;
  for (const PartMomentumBudget& b : shot.result.momentum_budget) {
    if (b.part != "projectile" || b.initial == 0.0) continue;
    // Impulses oppose the initial momentum: a loss is positive.
    const double to_pct = -100.0 / b.initial;
    loss.total = 100.0 - 100.0 * b.final / b.initial;
    loss.solid_contact = to_pct * b.solid_contact;
    loss.particle_face = to_pct * b.particle_face;
    loss.particle_particle = to_pct * b.particle_particle;
  }
  return loss;
}

// The leading projectile material's velocity (Measurements::front_velocity_pct) beside the
// experiment's residual: shown, never judged (the target is on the SPEC §4 centre of mass).
std::optional<double> front_velocity(const Shot& shot) {
  return shot.result.status == "ok" ? shot.result.measurements.front_velocity_pct : std::nullopt;
}

std::optional<double> front_error_pp(const Shot& shot, const ShotVerdict& verdict) {
  const std::optional<double> front = front_velocity(shot), exp = verdict.residual.ref.exp;
  return front && exp ? std::optional<double>(*front - *exp) : std::nullopt;
}

Table momentum_table(const std::vector<Shot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  t.header = {"shot", "t/D", "resid %", "exp", "loss %", "solid contact", "particle-face", "particle-particle",
              "front %", "front - exp pp"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const MomentumLoss loss = projectile_momentum_loss(shots[i]);
    const ShotVerdict& v = verdicts[i];
    t.rows.push_back({shots[i].id, format("%.3f", shots[i].t_over_d), format("%.1f", v.residual.ours),
                      format("%.1f", v.residual.ref.exp), format("%.1f", loss.total),
                      format("%.1f", loss.solid_contact), format("%.1f", loss.particle_face),
                      format("%.1f", loss.particle_particle), format("%.1f", front_velocity(shots[i])),
                      format("%+.1f", front_error_pp(shots[i], v))});
  }
  return t;
}

std::string beats_text(const Comparison& c) {
  if (!c.beats_best) return "n/a";
  return yes_no(c.beats_best) + " (" + yes_no(c.beats_lin) + ", " + yes_no(c.beats_nonlin) + ")";
}

Table verdict_table(const std::vector<Shot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  t.left_columns = 1;
  t.header = {"shot", "t/D", "residual", "hole", "cloud", "beats LS-DYNA: residual", "hole", "cloud"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (!shots[i].reference) continue;
    const ShotVerdict& v = verdicts[i];
    t.rows.push_back({shots[i].id, format("%.3f", shots[i].t_over_d), pass_text(v.residual.pass),
                      pass_text(v.hole.pass), pass_text(v.cloud.pass), beats_text(v.residual), beats_text(v.hole),
                      beats_text(v.cloud)});
  }
  return t;
}

// Per-target tallies over the reference rows.
struct Tally {
  int checked = 0, passed = 0, compared = 0, beaten = 0;
  void add(const Comparison& c) {
    if (c.pass) {
      ++checked;
      passed += *c.pass;
    }
    if (c.beats_best) {
      ++compared;
      beaten += *c.beats_best;
    }
  }
};

struct Summary {
  Tally residual, hole, cloud;
  int reference_shots = 0, errors = 0;
  double series_wall_s = 0, sum_wall_s = 0;
  int jobs = 0;
  int checked() const { return residual.checked + hole.checked + cloud.checked; }
  int passed() const { return residual.passed + hole.passed + cloud.passed; }
};

Summary summarize(const std::vector<Shot>& shots, const std::vector<ShotVerdict>& verdicts, double series_wall_s,
                  int jobs) {
  Summary s;
  s.series_wall_s = series_wall_s;
  s.jobs = jobs;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    s.sum_wall_s += shots[i].wall_s;
    s.errors += shots[i].result.status != "ok";
    if (!shots[i].reference) continue;
    ++s.reference_shots;
    s.residual.add(verdicts[i].residual);
    s.hole.add(verdicts[i].hole);
    s.cloud.add(verdicts[i].cloud);
  }
  return s;
}

std::string fraction(int a, int b) { return std::to_string(a) + "/" + std::to_string(b); }

std::string summary_lines(const Summary& s) {
  std::ostringstream out;
  out << "targets: " << fraction(s.passed(), s.checked()) << " pass (residual within "
      << format("%.1f", residual_tolerance_pp) << " pp " << fraction(s.residual.passed, s.residual.checked)
      << ", hole within " << format("%.0f", hole_tolerance_pct) << " % " << fraction(s.hole.passed, s.hole.checked)
      << ", cloud within " << format("%.0f", cloud_tolerance_pct) << " % "
      << fraction(s.cloud.passed, s.cloud.checked) << ") over " << s.reference_shots << " reference shots: "
      << (s.checked() > 0 && s.passed() == s.checked() ? "PASS" : "FAIL") << "\n";
  out << "beats LS-DYNA (better of lin/nonlin): residual " << fraction(s.residual.beaten, s.residual.compared)
      << ", hole " << fraction(s.hole.beaten, s.hole.compared) << ", cloud "
      << fraction(s.cloud.beaten, s.cloud.compared) << "\n";
  out << "runs in error: " << s.errors << "\n";
  out << "wall time: series " << format("%.1f", s.series_wall_s) << " s on " << s.jobs
      << (s.jobs == 1 ? " thread" : " threads") << ", sum of runs " << format("%.1f", s.sum_wall_s) << " s\n";
  return out.str();
}

// Simulated time reached on the scene's clock (us after first contact for these scenes).
double time_reached_us(const Shot& shot) {
  const Scene& scene = shot.scene;
  const double start = scene.time.relative_to_impact ? scene.projectile_gap / (shot.velocity_km_s * 1e3) : 0.0;
  return (shot.result.time - start) * 1e6;
}

std::string error_lines(const std::vector<Shot>& shots) {
  std::string out;
  for (const Shot& s : shots)
    if (s.result.status != "ok")
      out += s.id + " (stopped at t = " + format("%.2f", time_reached_us(s)) + " us): " + s.result.error + "\n";
  return out;
}

json comparison_json(const Comparison& c, const char* error_key) {
  return {{"ours", value_or_null(c.ours)},
          {"exp", value_or_null(c.ref.exp)},
          {"lsdyna_lin", value_or_null(c.ref.lin)},
          {"lsdyna_nonlin", value_or_null(c.ref.nonlin)},
          {error_key, value_or_null(c.error)},
          {"pass", value_or_null(c.pass)},
          {"beats_lsdyna", value_or_null(c.beats_best)},
          {"beats_lin", value_or_null(c.beats_lin)},
          {"beats_nonlin", value_or_null(c.beats_nonlin)}};
}

json tally_json(const Tally& t, double tolerance, const char* unit) {
  return {{"tolerance", tolerance}, {"unit", unit},         {"checked", t.checked},
          {"passed", t.passed},     {"compared_with_lsdyna", t.compared}, {"beats_lsdyna", t.beaten}};
}

json validation_json(const ValidateArgs& args, const fs::path& scenes, const fs::path& reference_file,
                     const std::vector<Shot>& shots, const std::vector<ShotVerdict>& verdicts, const Summary& s) {
  json j;
  j["series"] = args.series;
  j["scenes_dir"] = scenes.string();
  j["reference_file"] = reference_file.string();
  j["out_dir"] = args.out_dir;
  j["overrides"] = args.overrides;
  j["definitions"] = "docs/measurements.md";
  j["lsdyna_comparison"] = lsdyna_rule;
  j["shots"] = json::array();
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const Shot& shot = shots[i];
    const RunResult& r = shot.result;
    const bool ok = r.status == "ok";
    json row;
    row["shot"] = shot.id;
    row["t_mm"] = shot.thickness_mm;
    row["t_over_d"] = shot.t_over_d;
    row["v_km_s"] = shot.velocity_km_s;
    row["d_mm"] = shot.diameter_mm;
    row["reference"] = shot.reference.has_value();
    row["status"] = r.status;
    row["error"] = ok ? json(nullptr) : json(r.error);
    row["stop_reason"] = r.stop_reason;
    row["time_reached_us"] = finite_or_null(time_reached_us(shot));
    row["residual_velocity_pct"] = comparison_json(verdicts[i].residual, "error_pp");
    row["hole_diameter_mm"] = comparison_json(verdicts[i].hole, "error_pct");
    row["cloud_diameter_mm"] = comparison_json(verdicts[i].cloud, "error_pct");
    const MomentumLoss loss = projectile_momentum_loss(shot);
    row["projectile_momentum_loss_pct"] = {{"total", value_or_null(loss.total)},
                                           {"solid_contact", value_or_null(loss.solid_contact)},
                                           {"particle_face", value_or_null(loss.particle_face)},
                                           {"particle_particle", value_or_null(loss.particle_particle)}};
    row["front_velocity_pct"] = {{"ours", value_or_null(front_velocity(shot))},
                                 {"minus_exp_residual_pp", value_or_null(front_error_pp(shot, verdicts[i]))}};
    row["converted_pct"] = value_or_null(ok ? r.measurements.converted_pct : std::nullopt);
    row["converted_by_temperature_pct"] =
        value_or_null(ok ? r.measurements.converted_by_temperature_pct : std::nullopt);
    row["energy_error"] = finite_or_null(r.energy_error);
    row["steps"] = r.steps;
    row["elements"] = r.elements;
    row["particles"] = r.particles;
    row["wall_s"] = finite_or_null(shot.wall_s);
    row["solver_wall_s"] = finite_or_null(r.wall_s);
    row["output_dir"] = shot.out_dir.string();
    j["shots"].push_back(row);
  }
  j["targets"] = {{"residual_velocity", tally_json(s.residual, residual_tolerance_pp, "percentage points")},
                  {"hole_diameter", tally_json(s.hole, hole_tolerance_pct, "% of exp")},
                  {"cloud_diameter", tally_json(s.cloud, cloud_tolerance_pct, "% of exp")},
                  {"reference_shots", s.reference_shots},
                  {"checked", s.checked()},
                  {"passed", s.passed()},
                  {"all_pass", s.checked() > 0 && s.passed() == s.checked()}};
  j["runs_in_error"] = s.errors;
  j["wall"] = {{"series_s", s.series_wall_s}, {"sum_of_runs_s", s.sum_wall_s}, {"jobs", s.jobs}};
  return j;
}

std::string validation_markdown(const ValidateArgs& args, const fs::path& reference_file, const Table& results,
                                const Table& verdicts, const Table& momentum, const Summary& s,
                                const std::string& errors) {
  std::ostringstream md;
  md << "# Validation: Piekutowski target-thickness series\n\n"
     << "D = 9.53 mm AA6061-T6 sphere on AA6061-T6 plates (SPEC §3); reference: `" << reference_file.string()
     << "` (experiment and the published LS-DYNA FEM/DEM results, lin = linear EOS, nonlin = "
        "Mie-Grüneisen).";
  if (!args.overrides.empty()) {
    md << " Overrides applied to every shot:";
    for (const std::string& o : args.overrides) md << " `--set " << o << "`";
    md << ".";
  }
  md << "\n\nDefinitions of the measurements: [docs/measurements.md](docs/measurements.md). resid = residual "
        "velocity, % of impact velocity; err pp = ours - exp in percentage points; hole / cloud err % = (ours - "
        "exp) / exp; conv % = projectile mass converted to particles, conv T % = share of it failed by "
        "temperature; E err = energy error; - = not measured (or the run ended in error).\n\n"
     << results.markdown() << "\n";
  if (!errors.empty()) {
    md << "## Runs in error\n\nThese count as failing every target.\n\n";
    std::istringstream lines(errors);
    for (std::string line; std::getline(lines, line);) md << "- " << line << "\n";
    md << "\n";
  }
  md << "## Targets (reference rows)\n\nResidual velocity within " << format("%.1f", residual_tolerance_pp)
     << " percentage points of experiment, hole diameter within " << format("%.0f", hole_tolerance_pct)
     << " %, cloud diameter within " << format("%.0f", cloud_tolerance_pct) << " % where measured. \"beats "
     << "LS-DYNA\": " << lsdyna_rule << "; a cell reads best (lin, nonlin).\n\n"
     << verdicts.markdown() << "\n";
  std::istringstream lines(summary_lines(s));
  for (std::string line; std::getline(lines, line);) md << "- " << line << "\n";
  md << "\n## The residual velocity taken apart\n\n"
     << "loss % = the projectile's loss of axial momentum by tau3, % of the impact momentum (100 - resid), "
        "and the share each kind of contact took (the run's `momentum_budget`; the three add up to the loss "
        "to round-off). front % = mean axial velocity of the leading projectile material (ahead of the "
        "cloud front that 98% of the projectile particle mass lies behind), % of impact, beside the "
        "experiment's resid: shown, not judged; the target is on the SPEC §4 centre of mass "
        "(docs/measurements.md).\n\n"
     << momentum.markdown();
  return md.str();
}

}  // namespace

int command_validate(const std::vector<std::string>& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
    std::cout << "usage: hvi validate piekutowski [--jobs N] [--out DIR] [--set key.path=value ...] [--json]\n\n"
              << validate_help;
    return exit_ok;
  }
  ValidateArgs parsed;
  fs::path scenes, reference_file;
  std::vector<Shot> shots;
  // Everything that can be bad input is checked here, before anything is written.
  try {
    parsed = parse_args(args);
    scenes = configs_dir() / "scenes" / parsed.series;
    reference_file = reference_dir() / (parsed.series + ".json");
    std::error_code exists_ec;
    if (!fs::exists(reference_file, exists_ec))
      throw ConfigError(reference_file.string(), "reference file not found (set HVI_REFERENCE_DIR)");
    shots = load_shots(scenes, parsed.overrides, load_reference(reference_file));
    for (Shot& shot : shots) {
      shot.out_dir = fs::path(parsed.out_dir) / shot.id;
      std::error_code ec;
      fs::create_directories(shot.out_dir, ec);
      if (ec)
        throw ConfigError("--out", "cannot create directory " + shot.out_dir.string() + ": " + ec.message());
    }
  } catch (const ConfigError& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  }

  const int jobs = study::resolve_jobs(parsed.jobs, shots.size());
  std::fprintf(stderr, "validate %s: %zu shots on %d %s into %s\n", parsed.series.c_str(), shots.size(), jobs,
               jobs == 1 ? "thread" : "threads", parsed.out_dir.c_str());
  const double series_wall_s = run_all(shots, jobs);

  std::vector<ShotVerdict> verdicts;
  for (const Shot& shot : shots) verdicts.push_back(judge(shot));
  const Summary summary = summarize(shots, verdicts, series_wall_s, jobs);
  const Table results = results_table(shots, verdicts);
  const Table verdict = verdict_table(shots, verdicts);
  const Table momentum = momentum_table(shots, verdicts);
  const std::string errors = error_lines(shots);
  const json report = validation_json(parsed, scenes, reference_file, shots, verdicts, summary);

  try {
    write_atomically(fs::path(parsed.out_dir) / "validation.json", report.dump(2) + "\n");
    write_atomically(fs::path(parsed.out_dir) / "validation.md",
                     validation_markdown(parsed, reference_file, results, verdict, momentum, summary, errors));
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
              << "residual velocity taken apart: momentum lost by kind of contact (% of impact), and the leading "
                 "material's velocity (front %, shown, not judged):\n"
              << momentum.text() << "\n"
              << summary_lines(summary) << "written: " << (fs::path(parsed.out_dir) / "validation.json").string()
              << ", " << (fs::path(parsed.out_dir) / "validation.md").string() << "\n";
  }
  return summary.errors > 0 ? exit_run_error : exit_ok;
}

}  // namespace hvi::cli
