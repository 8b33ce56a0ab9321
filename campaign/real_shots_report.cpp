#include "real_shots_report.hpp"

#include <algorithm>
#include <cstdio>

#include "json_values.hpp"
#include "printf_string.hpp"

namespace hvi {

using nlohmann::json;

namespace {

// The evidence in a few words for the table: the hole a perforation left, or the mass that spalled
// and the wall's opening (below the perforation threshold; 0 while the wall reaches the axis).
std::string evidence_summary(const RealShotResult& r) {
  const json& e = r.evidence;
  if (!e.is_object()) return "-";
  const json hole = e.value("hole_diameter_mm", json()), mass = e.value("mass_g", json());
  char text[96];
  if (r.outcome == Outcome::perforation && hole.is_number())
    std::snprintf(text, sizeof text, "hole %.2f mm", hole.get<double>());
  else if (r.outcome == Outcome::spall && mass.is_number() && hole.is_number())
    std::snprintf(text, sizeof text, "%.2f mg detached, opening %.2f mm", 1e3 * mass.get<double>(), hole.get<double>());
  else return "-";
  return text;
}

}  // namespace

RealShotsReport real_shots_report(const std::vector<RealShotResult>& results, double wall_s, int jobs,
                                  const std::vector<std::string>& overrides, const std::string& shots_file) {
  // Scores: a run in error is neither right nor wrong; it is counted apart. Failure is perforation
  // or spall (SPEC §5: the experiments' ballistic limit is the threshold of rear-wall perforation or
  // detached spall); the score counting perforation alone is kept beside it, for the earlier figures.
  int ours_right = 0, ours_scored = 0, eq_right = 0, errors = 0, perforation_only_right = 0;
  int tp = 0, tn = 0, fp = 0, fn = 0;
  // Our outcomes by the experiment's verdict: [experiment P?][perforation, spall, no_failure].
  int by_kind[2][3] = {{0, 0, 0}, {0, 0, 0}};
  json rows = json::array();
  std::vector<double> walls;
  std::string md =
      "# Real Whipple shots: simulated outcome against experiment\n\n"
      "Shots: " +
      shots_file +
      ". "
      "Ours: failure (perforation or spall, SPEC §5) = P, no_failure = NP; the outcome column says which. "
      "Equation: Christiansen Whipple (ble.md) for each shot's own geometry.\n\n"
      "| source | shot | V km/s | t_b mm | S mm | t_w mm | exp | ours | outcome | evidence | equation | wall s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RealShotResult& r : results) {
    const bool eq = empirical_predicts_failure(r.shot);
    eq_right += eq == r.shot.perforated;
    const bool ok = r.has_outcome();
    const bool ours = r.fails();
    if (ok) {
      ++ours_scored;
      ours_right += ours == r.shot.perforated;
      perforation_only_right += (r.outcome == Outcome::perforation) == r.shot.perforated;
      (ours ? (r.shot.perforated ? tp : fp) : (r.shot.perforated ? fn : tn))++;
      by_kind[r.shot.perforated ? 1 : 0][r.outcome == Outcome::perforation ? 0 : r.outcome == Outcome::spall ? 1 : 2]++;
    } else {
      ++errors;
    }
    walls.push_back(r.wall_s);
    rows.push_back({{"source", r.shot.source},
                    {"shot", r.shot.shot_id},
                    {"velocity_km_s", r.shot.velocity_km_s},
                    {"bumper_mm", r.shot.bumper_thickness_mm},
                    {"standoff_mm", r.shot.standoff_mm},
                    {"wall_mm", r.shot.wall_thickness_mm},
                    {"diameter_mm", r.shot.diameter_mm},
                    {"angle_deg", r.shot.angle_deg},
                    {"experiment", perforation_text(r.shot.perforated)},
                    {"status", to_string(r.status)},
                    {"outcome", to_string(r.outcome)},
                    {"ours", ok ? json(perforation_text(ours)) : json()},
                    {"equation", perforation_text(eq)},
                    {"error", r.error},
                    {"stop_reason", r.stop_reason ? to_string(*r.stop_reason) : ""},
                    {"energy_error", r.energy_error},
                    {"wall_s", r.wall_s},
                    {"evidence", r.evidence}});
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %s | %.2f | %.2f | %.1f | %.2f | %s | %s | %s | %s | %s | %.1f |\n",
                  r.shot.source.c_str(),
                  (r.shot.shot_id + (r.shot.angle_deg > 0 ? printf_string(" (%g°)", r.shot.angle_deg) : "")).c_str(),
                  r.shot.velocity_km_s, r.shot.bumper_thickness_mm, r.shot.standoff_mm, r.shot.wall_thickness_mm,
                  perforation_text(r.shot.perforated), ok ? perforation_text(ours) : "-",
                  ok ? std::string(to_string(r.outcome)).c_str() : ("error: " + r.error).c_str(),
                  ok ? evidence_summary(r).c_str() : "-", perforation_text(eq), r.wall_s);
    md += line;
  }
  std::sort(walls.begin(), walls.end());
  const double median_wall = walls.empty() ? 0 : walls[walls.size() / 2];
  char summary[1536];
  std::snprintf(summary, sizeof summary,
                "\n%zu shots: ours right on %d of %d scored (%.0f%%; %d runs in error, not scored), the equation on "
                "%d of %zu (%.0f%%); counting perforation alone as failure, ours right on %d.\n"
                "Ours: %d failures seen of %d (P), %d false failures of %d (NP).\n"
                "By kind: of the P shots %d perforation, %d spall, %d no_failure; of the NP shots %d perforation, "
                "%d spall, %d no_failure.\n"
                "Wall time %.1f s (%d jobs), median %.1f s per shot.\n",
                results.size(), ours_right, ours_scored, ours_scored ? 100.0 * ours_right / ours_scored : 0.0, errors,
                eq_right, results.size(), results.empty() ? 0.0 : 100.0 * eq_right / results.size(),
                perforation_only_right, tp, tp + fn, fp, fp + tn, by_kind[1][0], by_kind[1][1], by_kind[1][2],
                by_kind[0][0], by_kind[0][1], by_kind[0][2], wall_s, jobs, median_wall);
  md += summary;
  RealShotsReport report;
  report.markdown = md;
  report.errors = errors;
  report.document = {
      {"shots", rows},
      {"scored", ours_scored},
      {"failure", "perforation or spall"},
      {"ours_right", ours_right},
      {"ours_right_perforation_only", perforation_only_right},
      {"errors", errors},
      {"equation_right", eq_right},
      {"true_failures", tp},
      {"missed_failures", fn},
      {"false_failures", fp},
      {"true_holds", tn},
      {"by_kind",
       {{"P", {{"perforation", by_kind[1][0]}, {"spall", by_kind[1][1]}, {"no_failure", by_kind[1][2]}}},
        {"NP", {{"perforation", by_kind[0][0]}, {"spall", by_kind[0][1]}, {"no_failure", by_kind[0][2]}}}}},
      {"wall_s", wall_s},
      {"median_shot_wall_s", median_wall},
      {"jobs", jobs},
      {"overrides", overrides}};
  return report;
}

namespace {

// One mark per grid diameter, smallest first: F fails, . holds, E error; the shot's own in brackets.
std::string verdict_strip(const RealShotScan& scan) {
  std::string s;
  for (const RealShotResult& r : scan.runs) {
    const char mark = !r.has_outcome() ? 'E' : r.fails() ? 'F' : '.';
    if (r.shot.diameter_mm == scan.shot.diameter_mm) s += std::string("[") + mark + "]";
    else s += mark;
  }
  return s;
}

}  // namespace

RealShotsReport real_shots_scan_report(const std::vector<RealShotScan>& scans, const TransitionScanParams& params,
                                       double wall_s, int jobs, const std::vector<std::string>& overrides,
                                       const std::string& shots_file) {
  int right = 0, called = 0, undecided = 0, no_p = 0, single_right = 0, single_scored = 0, eq_right = 0, errors = 0;
  int runs = 0;
  double brier = 0, eq_brier_on_scored = 0;
  json rows = json::array();
  std::string md = "# Real Whipple shots scored by P(fail)\n\nShots: " + shots_file +
                   printf_string(
                       ". Each shot run at %d diameters over d (1 ± %g%%), everything else the shot's; "
                       "P(fail) at the shot's diameter from the logistic fit of those verdicts "
                       "(failure = perforation or spall, SPEC §5; campaign/real_shots_scan.hpp). Ours: P "
                       "when P(fail) > 1/2, NP when < 1/2. Single run: the shot's own diameter alone. "
                       "Equation: Christiansen Whipple (ble.md) for each shot's own geometry.\n\n",
                       params.points, params.half_width_pct) +
                   "| source | shot | V km/s | t_b mm | S mm | t_w mm | d mm | exp | grid (F fails, . holds, [own]) | "
                   "P(fail) | ours | single run | equation | wall s |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RealShotScan& scan : scans) {
    const RealShot& shot = scan.shot;
    const bool y = shot.perforated;
    const bool eq = empirical_predicts_failure(shot);
    eq_right += eq == y;
    double shot_wall = 0;
    const RealShotResult* own = nullptr;
    for (const RealShotResult& r : scan.runs) {
      ++runs;
      shot_wall += r.wall_s;
      errors += !r.has_outcome();
      if (r.shot.diameter_mm == shot.diameter_mm) own = &r;
    }
    if (own && own->has_outcome()) {
      ++single_scored;
      single_right += own->fails() == y;
    }
    std::string ours = "-";
    if (!scan.p_fail) {
      ++no_p;
    } else {
      brier += (*scan.p_fail - y) * (*scan.p_fail - y);
      eq_brier_on_scored += (eq != y);
      if (*scan.p_fail == 0.5) {
        ++undecided;
        ours = "1/2";
      } else {
        ++called;
        const bool p = *scan.p_fail > 0.5;
        right += p == y;
        ours = perforation_text(p);
      }
    }
    json grid = json::array();
    for (const RealShotResult& r : scan.runs)
      grid.push_back({{"diameter_mm", r.shot.diameter_mm},
                      {"status", to_string(r.status)},
                      {"outcome", to_string(r.outcome)},
                      {"error", r.error},
                      {"wall_s", r.wall_s}});
    rows.push_back({{"source", shot.source},
                    {"shot", shot.shot_id},
                    {"velocity_km_s", shot.velocity_km_s},
                    {"bumper_mm", shot.bumper_thickness_mm},
                    {"standoff_mm", shot.standoff_mm},
                    {"wall_mm", shot.wall_thickness_mm},
                    {"diameter_mm", shot.diameter_mm},
                    {"angle_deg", shot.angle_deg},
                    {"experiment", perforation_text(y)},
                    {"grid", std::move(grid)},
                    {"fit", to_json(scan.fit)},
                    {"p_fail", value_or_null(scan.p_fail)},
                    {"ours", ours == "-" || ours == "1/2" ? json() : json(ours)},
                    {"single_run", own && own->has_outcome() ? json(perforation_text(own->fails())) : json()},
                    {"equation", perforation_text(eq)},
                    {"wall_s", shot_wall}});
    md += printf_string("| %s | %s | %.2f | %.2f | %.1f | %.2f | %.3g | %s | %s | %s | %s | %s | %s | %.1f |\n",
                        shot.source.c_str(), shot.shot_id.c_str(), shot.velocity_km_s, shot.bumper_thickness_mm,
                        shot.standoff_mm, shot.wall_thickness_mm, shot.diameter_mm, perforation_text(y),
                        verdict_strip(scan).c_str(), scan.p_fail ? printf_string("%.2f", *scan.p_fail).c_str() : "-",
                        ours.c_str(), own && own->has_outcome() ? perforation_text(own->fails()) : "-",
                        perforation_text(eq), shot_wall);
  }
  const int with_p = static_cast<int>(scans.size()) - no_p;
  md += printf_string(
      "\n%zu shots, %d runs (%d in error, left out of their fits). By P(fail): ours right on %d of %d called "
      "(%d at exactly 1/2, %d without P); the single run right on %d of %d; the equation on %d of %zu.\n"
      "Brier score over the %d shots with P: ours %.3f, the equation %.3f (its 0/1 verdict: the error rate).\n"
      "Wall time %.1f s (%d jobs).\n",
      scans.size(), runs, errors, right, called, undecided, no_p, single_right, single_scored, eq_right, scans.size(),
      with_p, with_p ? brier / with_p : 0.0, with_p ? eq_brier_on_scored / with_p : 0.0, wall_s, jobs);
  RealShotsReport report;
  report.markdown = md;
  report.errors = errors;
  report.document = {{"shots", rows},
                     {"failure", "perforation or spall"},
                     {"transition_scan", to_json(params)},
                     {"ours_right", right},
                     {"ours_called", called},
                     {"undecided", undecided},
                     {"without_p", no_p},
                     {"single_run_right", single_right},
                     {"single_run_scored", single_scored},
                     {"equation_right", eq_right},
                     {"brier_ours", with_p ? json(brier / with_p) : json()},
                     {"brier_equation", with_p ? json(eq_brier_on_scored / with_p) : json()},
                     {"errors", errors},
                     {"wall_s", wall_s},
                     {"jobs", jobs},
                     {"overrides", overrides}};
  return report;
}

}  // namespace hvi
