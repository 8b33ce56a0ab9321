#include "piekutowski_report.hpp"

#include <sstream>

#include "output_files.hpp"

namespace hvi::study {

using nlohmann::json;

namespace {

const char* const lsdyna_rule =
    "ours beats LS-DYNA on a metric when |ours - exp| < min(|lin - exp|, |nonlin - exp|) (the better of "
    "the two published LS-DYNA FEM/DEM models); beats_lin / beats_nonlin compare with each one alone";

std::string fraction(int a, int b) { return std::to_string(a) + "/" + std::to_string(b); }

std::string pass_text(const std::optional<bool>& pass) { return !pass ? "n/a" : *pass ? "PASS" : "FAIL"; }
std::string yes_no(const std::optional<bool>& b) { return !b ? "n/a" : *b ? "yes" : "no"; }

// Where the projectile's axial momentum went (RunResult::momentum_budget): its loss, % of the
// impact momentum, in all and by the kind of contact that took it. The centre-of-mass velocity
// (com_velocity_pct) is 100 minus the loss, so this takes it apart.
struct MomentumLoss {
  std::optional<double> total, solid_contact, particle_face, particle_particle;
};

MomentumLoss projectile_momentum_loss(const SeriesShot& shot) {
  MomentumLoss loss;
  if (shot.run.result.status != RunStatus::ok) return loss;
  for (const PartMomentumBudget& b : shot.run.result.momentum_budget) {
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
// experiment's residual: shown, never judged (the target is on SPEC §4's centre-disc velocity).
std::optional<double> front_velocity(const SeriesShot& shot) {
  return shot.run.result.status == RunStatus::ok ? shot.run.result.measurements.front_velocity_pct : std::nullopt;
}

std::optional<double> front_error_pp(const SeriesShot& shot, const ShotVerdict& verdict) {
  const std::optional<double> front = front_velocity(shot), exp = verdict.residual.ref.exp;
  return front && exp ? std::optional<double>(*front - *exp) : std::nullopt;
}

std::string beats_text(const Comparison& c) {
  if (!c.beats_best) return "n/a";
  return yes_no(c.beats_best) + " (" + yes_no(c.beats_lin) + ", " + yes_no(c.beats_nonlin) + ")";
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
  return {{"tolerance", tolerance},
          {"unit", unit},
          {"checked", t.checked},
          {"passed", t.passed},
          {"compared_with_lsdyna", t.compared},
          {"beats_lsdyna", t.beaten}};
}

}  // namespace

Table results_table(const std::vector<SeriesShot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  // resid: SPEC §4's centre-disc velocity, judged against the experiment; com: the centre of
  // mass, beside the published LS-DYNA models' (lin, nonlin), which reported that.
  t.header = {"shot", "t/D",   "V km/s",   "resid %", "exp",   "err pp", "com %",    "lin",   "nonlin", "hole mm",
              "exp",  "err %", "cloud mm", "exp",     "err %", "conv %", "conv T %", "E err", "status", "wall s"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const SeriesShot& s = shots[i];
    const ShotVerdict& v = verdicts[i];
    const Measurements& m = s.run.result.measurements;
    const bool ok = s.run.result.status == RunStatus::ok;
    t.rows.push_back({s.run.id,
                      format("%.3f", s.t_over_d),
                      format("%.2f", s.velocity_km_s),
                      format("%.1f", v.residual.ours),
                      format("%.1f", v.residual.ref.exp),
                      format("%+.1f", v.residual.error),
                      format("%.1f", ok ? m.com_velocity_pct : std::nullopt),
                      format("%.1f", v.residual.ref.lin),
                      format("%.1f", v.residual.ref.nonlin),
                      format("%.1f", v.hole.ours),
                      format("%.1f", v.hole.ref.exp),
                      format("%+.0f", v.hole.error),
                      format("%.1f", v.cloud.ours),
                      format("%.0f", v.cloud.ref.exp),
                      format("%+.0f", v.cloud.error),
                      format("%.1f", ok ? m.converted_pct : std::nullopt),
                      format("%.1f", ok ? m.converted_by_temperature_pct : std::nullopt),
                      format("%.1e", std::optional<double>(s.run.result.energy_error)),
                      std::string(to_string(s.run.result.status)),
                      format("%.1f", s.run.wall_s)});
  }
  return t;
}

Table momentum_table(const std::vector<SeriesShot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  t.header = {"shot",    "t/D", "com %",   "loss %",        "solid contact", "particle-face", "particle-particle",
              "resid %", "exp", "front %", "front - exp pp"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const MomentumLoss loss = projectile_momentum_loss(shots[i]);
    const ShotVerdict& v = verdicts[i];
    const RunResult& r = shots[i].run.result;
    const std::optional<double> com =
        r.status == RunStatus::ok ? r.measurements.com_velocity_pct : std::optional<double>();
    t.rows.push_back({shots[i].run.id, format("%.3f", shots[i].t_over_d), format("%.1f", com),
                      format("%.1f", loss.total), format("%.1f", loss.solid_contact),
                      format("%.1f", loss.particle_face), format("%.1f", loss.particle_particle),
                      format("%.1f", v.residual.ours), format("%.1f", v.residual.ref.exp),
                      format("%.1f", front_velocity(shots[i])), format("%+.1f", front_error_pp(shots[i], v))});
  }
  return t;
}

Table verdict_table(const std::vector<SeriesShot>& shots, const std::vector<ShotVerdict>& verdicts) {
  Table t;
  t.left_columns = 1;
  t.header = {"shot", "t/D", "residual", "hole", "cloud", "beats LS-DYNA: residual", "hole", "cloud"};
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (!shots[i].reference) continue;
    const ShotVerdict& v = verdicts[i];
    t.rows.push_back({shots[i].run.id, format("%.3f", shots[i].t_over_d), pass_text(v.residual.pass),
                      pass_text(v.hole.pass), pass_text(v.cloud.pass), beats_text(v.residual), beats_text(v.hole),
                      beats_text(v.cloud)});
  }
  return t;
}

std::string summary_lines(const SeriesSummary& s) {
  std::ostringstream out;
  out << "targets: " << fraction(s.passed(), s.checked()) << " pass (residual within "
      << format("%.1f", residual_tolerance_pp) << " pp " << fraction(s.residual.passed, s.residual.checked)
      << ", hole within " << format("%.0f", hole_tolerance_pct) << " % " << fraction(s.hole.passed, s.hole.checked)
      << ", cloud within " << format("%.0f", cloud_tolerance_pct) << " % " << fraction(s.cloud.passed, s.cloud.checked)
      << ") over " << s.reference_shots
      << " reference shots: " << (s.checked() > 0 && s.passed() == s.checked() ? "PASS" : "FAIL") << "\n";
  out << "beats LS-DYNA (better of lin/nonlin): residual " << fraction(s.residual.beaten, s.residual.compared)
      << ", hole " << fraction(s.hole.beaten, s.hole.compared) << ", cloud "
      << fraction(s.cloud.beaten, s.cloud.compared) << "\n";
  out << "runs in error: " << s.errors << "\n";
  out << "wall time: series " << format("%.1f", s.series_wall_s) << " s on " << s.jobs
      << (s.jobs == 1 ? " thread" : " threads") << ", sum of runs " << format("%.1f", s.sum_wall_s) << " s\n";
  return out.str();
}

std::string error_lines(const std::vector<SeriesShot>& shots) {
  std::string out;
  for (const SeriesShot& s : shots)
    if (s.run.result.status != RunStatus::ok)
      out += s.run.id + " (stopped at t = " + format("%.2f", time_reached_us(s)) + " us): " + s.run.result.error + "\n";
  return out;
}

json validation_json(const SeriesSetting& setting, const std::vector<SeriesShot>& shots,
                     const std::vector<ShotVerdict>& verdicts, const SeriesSummary& s) {
  json j;
  j["series"] = setting.series;
  j["scenes_dir"] = setting.scenes_dir.string();
  j["reference_file"] = setting.reference_file.string();
  j["out_dir"] = setting.out_dir;
  j["overrides"] = setting.overrides;
  j["definitions"] = "docs/measurements.md";
  j["lsdyna_comparison"] = lsdyna_rule;
  j["shots"] = json::array();
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const SeriesShot& shot = shots[i];
    const RunResult& r = shot.run.result;
    const bool ok = r.status == RunStatus::ok;
    json row;
    row["shot"] = shot.run.id;
    row["t_mm"] = shot.thickness_mm;
    row["t_over_d"] = shot.t_over_d;
    row["v_km_s"] = shot.velocity_km_s;
    row["d_mm"] = shot.diameter_mm;
    row["reference"] = shot.reference.has_value();
    row["status"] = to_string(r.status);
    row["error"] = ok ? json(nullptr) : json(r.error);
    row["stop_reason"] = to_string(r.stop_reason);
    row["time_reached_us"] = finite_or_null(time_reached_us(shot));
    row["residual_velocity_pct"] = comparison_json(verdicts[i].residual, "error_pp");
    row["hole_diameter_mm"] = comparison_json(verdicts[i].hole, "error_pct");
    row["cloud_diameter_mm"] = comparison_json(verdicts[i].cloud, "error_pct");
    const MomentumLoss loss = projectile_momentum_loss(shot);
    row["projectile_momentum_loss_pct"] = {{"total", value_or_null(loss.total)},
                                           {"solid_contact", value_or_null(loss.solid_contact)},
                                           {"particle_face", value_or_null(loss.particle_face)},
                                           {"particle_particle", value_or_null(loss.particle_particle)}};
    row["com_velocity_pct"] = {{"ours", value_or_null(ok ? r.measurements.com_velocity_pct : std::nullopt)},
                               {"lsdyna_lin", value_or_null(verdicts[i].residual.ref.lin)},
                               {"lsdyna_nonlin", value_or_null(verdicts[i].residual.ref.nonlin)}};
    row["front_velocity_pct"] = {{"ours", value_or_null(front_velocity(shot))},
                                 {"minus_exp_residual_pp", value_or_null(front_error_pp(shot, verdicts[i]))}};
    row["converted_pct"] = value_or_null(ok ? r.measurements.converted_pct : std::nullopt);
    row["converted_by_temperature_pct"] =
        value_or_null(ok ? r.measurements.converted_by_temperature_pct : std::nullopt);
    row["energy_error"] = finite_or_null(r.energy_error);
    row["steps"] = r.steps;
    row["elements"] = r.elements;
    row["particles"] = r.particles;
    row["wall_s"] = finite_or_null(shot.run.wall_s);
    row["solver_wall_s"] = finite_or_null(r.wall_s);
    row["output_dir"] = shot.run.out_dir.string();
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

std::string validation_markdown(const SeriesSetting& setting, const Table& results, const Table& verdicts,
                                const Table& momentum, const SeriesSummary& s, const std::string& errors) {
  std::ostringstream md;
  md << "# Validation: Piekutowski target-thickness series\n\n"
     << "D = 9.53 mm AA6061-T6 sphere on AA6061-T6 plates (SPEC §3); reference: `" << setting.reference_file.string()
     << "` (experiment and the published LS-DYNA FEM/DEM results, lin = linear EOS, nonlin = "
        "Mie-Grüneisen).";
  if (!setting.overrides.empty()) {
    md << " Overrides applied to every shot:";
    for (const std::string& o : setting.overrides) md << " `--set " << o << "`";
    md << ".";
  }
  md << "\n\nDefinitions of the measurements: [docs/measurements.md](docs/measurements.md). resid = residual "
        "velocity (SPEC §4: the leading half of the projectile's mass), % of impact velocity, judged against "
        "exp; com = centre-of-mass velocity, beside the published LS-DYNA figures lin / nonlin (which "
        "measured that); err pp = ours - exp in percentage points; hole / cloud err % = (ours - "
        "exp) / exp; conv % = projectile mass converted to particles, conv T % = share of it failed by "
        "temperature; E err = energy error; - = not measured (or the run ended in "
        "error).\n\n"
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
  md << "\n## Where the projectile's momentum went\n\n"
     << "com % = the projectile's centre-of-mass velocity at tau3 (what the published simulations reported); "
        "loss % = its loss of axial momentum, % of the impact momentum (100 - com), and the share each kind "
        "of contact took (the run's `momentum_budget`; the three add up to the loss to round-off). resid % = "
        "SPEC §4's centre-disc velocity (the leading half of the projectile's mass), the judged figure. "
        "front % = mean axial velocity of the leading projectile material (ahead of the cloud front that 98% "
        "of the projectile particle mass lies behind), % of impact: shown, not judged (docs/measurements.md)."
        "\n\n"
     << momentum.markdown();
  return md.str();
}

}  // namespace hvi::study
