#include "stability_cases.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "machine_info.hpp"
#include "material_io.hpp"
#include "output_files.hpp"
#include "run_result_json.hpp"
#include "scene_io.hpp"
#include "scene_variant.hpp"
#include "table.hpp"

namespace hvi::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* const kPiekutowski = "scenes/piekutowski/4-1283.json";
const char* const kWhipple = "scenes/whipple.json";

// Bounds. Energy: the solver stops any run beyond solver.energy_error_limit (5%); a case asks for
// much less. These runs measure 0.02-0.4%, so 1% leaves a factor 2.5 or more for compiler and
// platform differences while still catching a ledger that drifts. Wall time: the runs take
// 0.01-4 s on one core of the development machine; 60 s allows a loaded shared machine 15x and
// still stops a run that has stalled (a step shrinking towards zero without tripping the collapse
// guard would otherwise run for hours).
constexpr double kEnergyBound = 0.01;
constexpr double kWallBound = 60;
const char* const kBoundNote =
    "energy error < 1% (the solver stops at 5%; these runs measure 0.02-0.4%); wall < 60 s (runs take 0.01-4 s)";

json tiny_elements_graded() {
  // A 1 mm sphere at 7 km/s on a 0.5 mm plate whose mesh is 0.05 mm at the axis (to r = 1 mm) and
  // then doubles per element up to 2 mm: ten layers of 0.05 mm elements beside 2 mm wide ones
  // (aspect ratio 40) and a global step set by the tiny ones.
  return {{"name", "tiny_elements_graded"},
          {"description", "locally tiny elements (0.05 mm) next to coarse ones (2 mm), issue 6 stability case"},
          {"projectile", {{"material", "aa6061-t6"}, {"diameter_mm", 1.0}, {"velocity_km_s", 7.0}, {"gap_mm", 0.05}}},
          {"target", {{"material", "aa6061-t6"}, {"thickness_mm", 0.5}, {"radius_mm", 20}}},
          {"mesh", {{"size_mm", 0.05}, {"fine_radius_mm", 1.0}, {"growth", 2.0}, {"max_size_mm", 2.0}}},
          {"time", {{"end_us", 5.0}}},
          {"output", {{"hdf5", false}, {"pictures", false}}}};
}

json tiny_elements_contact() {
  // A coarse impactor (1 mm cells) at 7 km/s on a plate of 0.05 mm cells (r < 2 mm) beside a ring
  // of 1 mm cells: contact between faces 20 times longer than the elements they touch, across
  // nodal masses 400 times apart.
  const auto block = [](const char* name, std::vector<double> r, std::vector<double> z, std::vector<int> cells,
                        double vz) {
    return json{{"name", name}, {"material", "aa6061-t6"}, {"r_mm", r},
                {"z_mm", z},    {"cells", cells},          {"velocity_m_s", {0.0, vz}}};
  };
  return {{"name", "tiny_elements_contact"},
          {"description", "0.05 mm elements struck by and beside 1 mm ones, issue 6 stability case"},
          {"blocks",
           {block("impactor", {0, 4}, {0.05, 4.05}, {4, 4}, -7000.0), block("fine", {0, 2}, {-0.5, 0}, {40, 10}, 0.0),
            block("coarse", {2, 10}, {-0.5, 0}, {8, 1}, 0.0)}},
          {"time", {{"end_us", 3.0}}},
          {"output", {{"hdf5", false}, {"pictures", false}}}};
}

StabilityCase make_case(std::string id, std::string description, std::string scene_file, json document,
                        std::vector<std::string> overrides, StabilityCase::Expect expect, std::string error_contains,
                        double energy_bound, std::string bound_note) {
  StabilityCase c;
  c.id = std::move(id);
  c.description = std::move(description);
  c.scene_file = std::move(scene_file);
  c.document = std::move(document);
  c.overrides = std::move(overrides);
  c.expect = expect;
  c.error_contains = std::move(error_contains);
  c.energy_bound = energy_bound;
  c.max_wall_s = kWallBound;
  c.bound_note = std::move(bound_note);
  return c;
}

std::vector<StabilityCase> make_cases() {
  using E = StabilityCase::Expect;
  // The Piekutowski-based cases run at the paper's 0.25 mm and drop the scene's snapshot times
  // (tau1 = -3.1 us lies before the start of a faster run).
  const std::vector<std::string> base = {"mesh.size_mm=0.25", "time.snapshots_us=[]", "output.hdf5=false",
                                         "output.pictures=false"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> all = base;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  std::vector<StabilityCase> cases;
  cases.push_back(make_case("impact_14_km_s", "Piekutowski 4-1283 (t/D 0.10) at 14 km/s, the top of SPEC §3's range",
                            kPiekutowski, {}, with({"projectile.velocity_km_s=14"}), E::ok, "", kEnergyBound,
                            kBoundNote));
  cases.push_back(make_case(
      "impact_20_km_s", "Piekutowski 4-1283 at 20 km/s, beyond the range (shock pressure ~4x that at 6.7 km/s)",
      kPiekutowski, {}, with({"projectile.velocity_km_s=20"}), E::ok, "", kEnergyBound, kBoundNote));
  cases.push_back(make_case("foil_0.1_mm",
                            "the 9.53 mm sphere at 6.72 km/s on a 0.1 mm foil: one layer of 0.1 x 0.25 mm elements",
                            kPiekutowski, {}, with({"target.thickness_mm=0.1"}), E::ok, "", kEnergyBound, kBoundNote));
  cases.push_back(make_case(
      "projectile_7800_kg_m3", "4-1283 with a projectile of density 7800 kg/m3 (steel-like) on the aluminium plate",
      kPiekutowski, {}, with({"projectile.material.density_kg_m3=7800"}), E::ok, "", kEnergyBound, kBoundNote));
  cases.push_back(make_case("tiny_elements_graded",
                            "1 mm sphere at 7 km/s on a plate meshed 0.05 mm at the axis, doubling per element to 2 mm",
                            "", tiny_elements_graded(), {}, E::ok, "", 0.02,
                            "energy error < 2% (measured 0.74%: point impacts on the finest elements ring grid-scale "
                            "modes, where the ledger is weakest, docs/solver.md); wall < 60 s (runs take 0.6-1 s)"));
  cases.push_back(make_case("tiny_elements_contact",
                            "coarse 1 mm impactor at 7 km/s on 0.05 mm elements beside 1 mm ones", "",
                            tiny_elements_contact(), {}, E::ok, "", kEnergyBound, kBoundNote));
  cases.push_back(make_case("tiny_elements_contact_20_km_s",
                            "the same at 20 km/s: tiny elements crushed past the Mie-Grueneisen fit (no real sound "
                            "speed) must convert, not poison the run with NaN",
                            "", tiny_elements_contact(), {"blocks[0].velocity_m_s=[0,-20000]"}, E::ok, "", kEnergyBound,
                            kBoundNote));
  cases.push_back(make_case("contact_penalty_2",
                            "4-1283 with solid contact penalty s = 2 (5x the default 0.4, 0.91 of the stability bound "
                            "4 - 4 f^2 = 2.2 at cfl_safety f = 0.67): marginal, honest either way",
                            kPiekutowski, {}, with({"solver.contact_penalty=2"}), E::either, "unstable contact", 0.02,
                            "ok with energy error < 2% (measured 1.06% at 0.5 mm), or stopped naming the unstable "
                            "contact (as at 0.25 and 0.125 mm); wall < 60 s"));
  cases.push_back(make_case("contact_penalty_4",
                            "4-1283 with contact penalty s = 4, the largest accepted: its spring alone rings at "
                            "omega dt = sqrt(s) = 2, the explicit limit, before the element's own stiffness is added",
                            kPiekutowski, {}, with({"solver.contact_penalty=4"}), E::either, "unstable contact", 0.02,
                            "stopped naming the unstable contact (before issue 12), or ok with energy error < 2% (as "
                            "contact_penalty_2; measured 1.39% at 0.5 mm): "
                            "since the spall limit and shock heating convert the contact's shocked elements within the "
                            "first steps, the solid contact no longer rings long enough to grow; wall < 60 s"));
  cases.push_back(make_case("grazing_thin_bumper",
                            "Whipple shield with a 0.05 mm bumper and a 10 mm projectile at 7 km/s (t/D = 0.005)",
                            kWhipple, {},
                            {"projectile.diameter_mm=10", "bumper.thickness_mm=0.05", "mesh.size_mm=0.5",
                             "time.snapshots_us=[]", "output.pictures=false"},
                            E::ok, "", kEnergyBound, kBoundNote));
  cases.push_back(make_case("energy_monitor",
                            "the 20 km/s case with solver.energy_error_limit = 0.02% (below the 0.076% it ends at with "
                            "SPH debris, 0.056% with DES): "
                            "the monitor must stop it",
                            kPiekutowski, {}, with({"projectile.velocity_km_s=20", "solver.energy_error_limit=0.0002"}),
                            E::error, "energy error", kEnergyBound,
                            "must stop with status error naming the energy error"));
  return cases;
}

std::string expected_text(const StabilityCase& c) {
  switch (c.expect) {
    case StabilityCase::Expect::ok: return "ok";
    case StabilityCase::Expect::error: return "error: " + c.error_contains;
    case StabilityCase::Expect::either: return "ok, or error: " + c.error_contains;
  }
  return "ok";
}

bool finite_opt(const std::optional<double>& x) { return !x || std::isfinite(*x); }

bool has_measurement(const Measurements& m) {
  return m.residual_velocity_pct || m.front_velocity_pct || m.hole_diameter_mm || m.cloud_diameter_mm ||
         m.converted_pct || m.converted_by_temperature_pct;
}

}  // namespace

const std::vector<StabilityCase>& stability_cases() {
  static const std::vector<StabilityCase> cases = make_cases();
  return cases;
}

const StabilityCase& stability_case(const std::string& id) {
  for (const StabilityCase& c : stability_cases())
    if (c.id == id) return c;
  throw std::out_of_range("no stability case " + id);
}

StudyRun prepare_stability_run(const StabilityCase& c, const std::string& out_dir) {
  StudyRun run;
  run.id = c.id;
  const std::string path = c.scene_file.empty() ? c.id + ".json" : (fs::path(config_dir()) / c.scene_file).string();
  if (c.scene_file.empty()) {
    run.resolved = c.document;
    for (const std::string& o : c.overrides) apply_override(run.resolved, o);
  } else {
    run.resolved = variant_json(path, c.overrides);
  }
  run.scene = variant_scene(run.resolved, path);
  run.max_wall_s = c.max_wall_s;
  if (!out_dir.empty()) run.out_dir = fs::path(out_dir) / c.id;
  return run;
}

StabilityVerdict judge_stability(const StabilityCase& c, const StudyRun& run) {
  StabilityVerdict v;
  const RunResult& r = run.result;
  const auto problem = [&](const std::string& p) { v.problems.push_back(p); };
  if (run.hit_wall_bound) problem("stopped at its wall-time bound of " + format("%.0f", c.max_wall_s) + " s");
  if (!all_numbers_finite(to_json(r))) problem("its JSON summary holds a non-finite number");
  const bool classified = run.scene.classify.enabled;
  if (r.status == RunStatus::ok) {
    // Everything an ok run reports is a number a user may plot: all finite.
    const Measurements& m = r.measurements;
    if (!finite_opt(m.residual_velocity_pct) || !finite_opt(m.front_velocity_pct) || !finite_opt(m.hole_diameter_mm) ||
        !finite_opt(m.cloud_diameter_mm) || !finite_opt(m.converted_pct) || !finite_opt(m.converted_by_temperature_pct))
      problem("a measurement is not finite");
    for (double x : {r.energy_error, r.momentum_error, r.time, r.final_dt, r.min_dt, r.hourglass_fraction, r.wall_s})
      if (!std::isfinite(x)) problem("a run figure is not finite");
    for (const HistorySample& h : r.history)
      if (!std::isfinite(h.energy.total()) || !std::isfinite(h.dt) || !std::isfinite(h.momentum_z)) {
        problem("its time history holds a non-finite value at t = " + format("%.3g", h.time * 1e6) + " us");
        break;
      }
    if (c.expect == StabilityCase::Expect::error)
      problem("expected status error (\"" + c.error_contains + "\"), got ok");
    if (!(r.energy_error < c.energy_bound))
      problem("energy error " + format("%.3g", r.energy_error) + " is not below its bound " +
              format("%.3g", c.energy_bound));
    if (classified && r.outcome != Outcome::perforation && r.outcome != Outcome::spall &&
        r.outcome != Outcome::no_failure)
      problem("an ok shield run must have a physical outcome (got \"" + std::string(to_string(r.outcome)) + "\")");
  } else {
    if (r.error.empty()) problem("status error without a reason");
    if (has_measurement(r.measurements)) problem("a run in error reports measurements");
    if (classified && r.outcome != Outcome::error)
      problem("a shield run in error has outcome \"" + std::string(to_string(r.outcome)) + "\", not error");
    if (!classified && r.outcome != Outcome::none)
      problem("a run in error has an outcome (\"" + std::string(to_string(r.outcome)) + "\")");
    if (c.expect == StabilityCase::Expect::ok) problem("ended in error: " + r.error);
    else if (r.error.find(c.error_contains) == std::string::npos)
      problem("error \"" + r.error + "\" does not name \"" + c.error_contains + "\"");
  }
  v.pass = v.problems.empty();
  return v;
}

json stability_json(const std::vector<StabilityCase>& cases, const std::vector<StudyRun>& runs, double wall_s,
                    const json& machine) {
  json j;
  j["study"] = "stability";
  j["machine"] = machine;
  j["wall_s"] = finite_or_null(wall_s);
  j["cases"] = json::array();
  int passed = 0;
  for (std::size_t i = 0; i < cases.size() && i < runs.size(); ++i) {
    const StabilityCase& c = cases[i];
    const StudyRun& run = runs[i];
    const RunResult& r = run.result;
    const StabilityVerdict v = judge_stability(c, run);
    passed += v.pass;
    j["cases"].push_back(
        {{"id", c.id},
         {"description", c.description},
         {"expected", expected_text(c)},
         {"status", to_string(r.status)},
         {"error", r.status == RunStatus::ok ? json(nullptr) : json(r.error)},
         {"outcome", r.outcome == Outcome::none ? json(nullptr) : json(to_string(r.outcome))},
         {"stop_reason", to_string(r.stop_reason)},
         {"energy_error", finite_or_null(r.energy_error)},
         {"energy_bound", c.energy_bound},
         {"wall_s", finite_or_null(run.wall_s)},
         {"max_wall_s", c.max_wall_s},
         {"bounds", c.bound_note},
         {"steps", r.steps},
         {"elements", r.elements},
         {"particles", r.particles},
         {"converted_elements", r.converted_elements},
         {"converted_by_distortion", r.converted_by_distortion},
         {"converted_by_safeguard",
          {{"folded", r.converted_folded},
           {"crushed", r.converted_crushed},
           {"small_step", r.converted_small_step},
           {"no_sound_speed", r.converted_no_sound_speed}}},
         {"min_dt_ns", finite_or_null(r.min_dt * 1e9)},
         {"residual_velocity_pct",
          value_or_null(r.status == RunStatus::ok ? r.measurements.residual_velocity_pct : std::nullopt)},
         {"pass", v.pass},
         {"problems", v.problems}});
  }
  j["passed"] = passed;
  j["total"] = cases.size();
  return j;
}

// "folded/crushed/small step/no sound speed" conversions of a case, from its JSON.
std::string safeguards(const json& c) {
  if (!c.contains("converted_by_safeguard")) return "-";
  const json& g = c["converted_by_safeguard"];
  std::string out;
  for (const char* key : {"folded", "crushed", "small_step", "no_sound_speed"})
    out.append(out.empty() ? "" : "/").append(format("%.0f", json_number(g, key)));
  return out;
}

std::vector<Block> stability_report(const json& doc, int heading_level) {
  std::vector<Block> out;
  out.push_back(heading(heading_level, "Stability suite"));
  std::string intro =
      "Each case ends `ok` with its energy error under its bound, or `error` with a reason, as it expects; never a "
      "non-finite number in its output, never an outcome from a run in error. " +
      std::to_string(doc.value("passed", 0)) + "/" + std::to_string(doc.value("total", 0)) + " pass; suite wall time " +
      format("%.1f", json_number(doc, "wall_s")) + " s" + machine_text(doc.value("machine", json())) +
      ". The same cases run under ctest (`ctest -R Stability`, tests/test_stability.cpp).";
  out.push_back(paragraph(intro));
  Table t;
  t.left_columns = 2;
  t.header = {"case",  "expected", "status", "outcome",   "energy error",
              "bound", "wall s",   "steps",  "min dt ns", "safeguard conversions fold/crush/step/no c",
              "pass"};
  std::vector<std::string> notes;
  for (const json& c : doc.at("cases")) {
    t.rows.push_back(
        {c.value("id", std::string()), c.value("expected", std::string()), c.value("status", std::string()),
         c["outcome"].is_string() ? c["outcome"].get<std::string>() : "-",
         format("%.2e", json_number(c, "energy_error")), format("%.2g", json_number(c, "energy_bound")),
         format("%.2f", json_number(c, "wall_s")), format("%.0f", json_number(c, "steps")),
         format("%.3g", json_number(c, "min_dt_ns")), safeguards(c), c.value("pass", false) ? "PASS" : "FAIL"});
    std::string note = std::string(1, '`');
    note += c.value("id", std::string()) + "`: " + c.value("description", std::string());
    if (c["error"].is_string()) note += " — error: " + c["error"].get<std::string>();
    for (const json& p : c.value("problems", json::array())) note += " — **problem**: " + p.get<std::string>();
    notes.push_back(note);
  }
  out.push_back(table_block(t));
  out.push_back(bullets(notes));
  return out;
}

}  // namespace hvi::study
