#include "failure_transition_study.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

#include "campaign_per_size.hpp"
#include "campaign_runner.hpp"  // verdict_of
#include "config_error.hpp"
#include "json_reader.hpp"
#include "machine_info.hpp"
#include "output_files.hpp"
#include "parallel_for.hpp"
#include "richardson.hpp"
#include "run_or_reuse.hpp"
#include "run_store.hpp"
#include "study_config.hpp"
#include "svg_plot.hpp"
#include "table.hpp"

namespace hvi::study {

using nlohmann::json;

FailureTransitionSpec failure_transition_from_json(const json& document, const std::string& path) {
  ObjectReader r(document, "");
  FailureTransitionSpec spec;
  const StudyHeader header = read_study_header(r, "failure_transition", "a failure-transition study", path);
  spec.name = header.name;
  spec.description = header.description;
  spec.campaign_path = read_file_path(r, "campaign", "campaign", path);
  spec.overrides = read_assignments(r, "set");
  spec.velocity_km_s = r.number("velocity_km_s", gt_le(0, 30));
  const std::vector<double> grid = r.numbers("diameter_grid_mm", 3, gt_le(0, 100));
  if (!(grid[1] > grid[0])) throw ConfigError(r.field("diameter_grid_mm"), "needs to > from ([from, to, step])");
  const double n = std::floor((grid[1] - grid[0]) / grid[2] + 1e-9);
  if (n < 4) throw ConfigError(r.field("diameter_grid_mm"), "needs at least 5 diameters ([from, to, step])");
  if (n > 400) throw ConfigError(r.field("diameter_grid_mm"), "more than 401 diameters ([from, to, step])");
  // On the 1e-4 mm grid the campaign rounds to, so that a stored run is found by its key.
  for (int i = 0; i <= static_cast<int>(n); ++i)
    spec.diameters_mm.push_back(std::round((grid[0] + i * grid[2]) * 1e4) / 1e4);
  if (r.has("sizes_mm")) {
    spec.sizes_mm = r.numbers("sizes_mm", 0, gt_le(0, 50));
    if (spec.sizes_mm.empty()) throw ConfigError(r.field("sizes_mm"), "needs at least one size");
    if (std::set<double>(spec.sizes_mm.begin(), spec.sizes_mm.end()).size() != spec.sizes_mm.size())
      throw ConfigError(r.field("sizes_mm"), "a size is given twice");
  }
  if (r.has("projectile_size_mm")) spec.projectile_size_mm = r.number("projectile_size_mm", gt_le(0, 50));
  r.finish();
  return spec;
}

json failure_transition_run_scene(const FailureTransitionStudy& study, std::size_t size, double diameter_mm) {
  json scene = campaign_run_scene(study.campaigns[size], study.spec.velocity_km_s, diameter_mm);
  if (study.spec.projectile_size_mm)
    scene["mesh"]["projectile_size_mm"] =
        projectile_mesh_mm(MeshRule{*study.spec.projectile_size_mm, 0.0}, diameter_mm);
  return scene;
}

namespace {

std::string projectile_mesh_text(const FailureTransitionSpec& spec) {
  return spec.projectile_size_mm
             ? format("%g", *spec.projectile_size_mm) + " mm at every size (only the shield refined)"
             : std::string("the shield mesh (projectile_elements_per_diameter = 0)");
}

}  // namespace

FailureTransitionStudy prepare_failure_transition(const FailureTransitionSpec& spec) {
  FailureTransitionStudy study;
  study.spec = spec;
  study.sizes_mm = spec.sizes_mm;
  std::sort(study.sizes_mm.begin(), study.sizes_mm.end(), std::greater<>());
  // The whole mesh at each h, projectile included, at the one velocity.
  std::vector<std::string> overrides = spec.overrides;
  overrides.push_back("velocities_km_s=[" + format("%.10g", spec.velocity_km_s) + "]");
  study.campaigns = campaigns_per_size(spec.campaign_path, overrides, study.sizes_mm, spec.name);
  return study;
}

void run_failure_transition(FailureTransitionStudy& study, const std::string& db_path, int jobs,
                            const std::function<void(const std::string&)>& progress) {
  study.jobs = jobs;
  study.db_path = db_path;
  study.machine = machine_info();
  const std::size_t nd = study.spec.diameters_mm.size();
  study.runs.assign(study.campaigns.size(), std::vector<FailureTransitionStudy::Run>(nd));
  RunStore store(db_path);
  std::mutex say;
  // Finest first: the longest runs start while the others fill the remaining threads.
  study.total_wall_s = parallel_for(study.campaigns.size() * nd, jobs, [&](std::size_t k) {
    const std::size_t i = study.campaigns.size() - 1 - k / nd, j = k % nd;
    FailureTransitionStudy::Run& out = study.runs[i][j];
    out.diameter_mm = study.spec.diameters_mm[j];
    try {
      bool reused = false;
      const StoredRun run = run_or_reuse(store, failure_transition_run_scene(study, i, out.diameter_mm), {}, &reused);
      out.status = run.status;
      out.outcome = run.outcome;
      out.error = run.error;
      out.verdict = verdict_of(run);
      out.wall_s = run.wall_s;
      out.energy_error = json_number(run.result, "energy_error");
      out.reused = reused;
    } catch (const std::exception& e) {
      out.status = "error";
      out.error = e.what();
      out.verdict = RunOutcome::errored(out.error);
    }
    if (progress) {
      const std::lock_guard<std::mutex> lock(say);
      progress("h = " + format("%g", study.sizes_mm[i]) + " mm, d = " + format("%g", out.diameter_mm) +
               " mm: " + (out.status == "ok" ? out.outcome : "error " + out.error) + " (" + format("%.1f", out.wall_s) +
               " s" + (out.reused ? ", stored" : "") + ")");
    }
  });
}

namespace {

// The fit of one size's runs (runs in error left out: SPEC §5, never an outcome).
FailureTransition fit_of(const std::vector<FailureTransitionStudy::Run>& runs) {
  std::vector<TransitionPoint> pts;
  for (const FailureTransitionStudy::Run& r : runs)
    if (!r.verdict.error) pts.push_back({r.diameter_mm, r.verdict.fails});
  return fit_failure_transition(pts);
}

// The verdicts in diameter order, one mark each ("5.2· 5.4F"), so the reversals can be read.
std::string verdict_strip(const json& runs) {
  std::string s;
  for (const json& r : runs) {
    const std::string v = r.value("verdict", std::string());
    if (!s.empty()) s += ' ';
    s += format("%g", r["diameter_mm"].get<double>());
    s += v == "fails" ? "F" : v == "holds" ? "·" : "E";
  }
  return s;
}

}  // namespace

json failure_transition_json(const FailureTransitionStudy& study) {
  json j;
  j["study"] = "failure_transition";
  j["name"] = study.spec.name;
  j["description"] = study.spec.description;
  j["campaign"] = study.spec.campaign_path;
  j["overrides"] = study.spec.overrides;
  j["velocity_km_s"] = study.spec.velocity_km_s;
  j["diameters_mm"] = study.spec.diameters_mm;
  j["sizes_mm"] = study.sizes_mm;
  j["projectile_mesh"] = projectile_mesh_text(study.spec);
  j["projectile_size_mm"] = value_or_null(study.spec.projectile_size_mm);
  j["method"] =
      "logistic maximum likelihood of P(fail | d) per size (campaign/failure_transition.hpp); failure = perforation "
      "or spall (SPEC §5); runs in error are left out";
  j["jobs"] = study.jobs;
  j["db"] = study.db_path;
  j["machine"] = study.machine;
  j["wall_s"] = finite_or_null(study.total_wall_s);
  std::optional<double> empirical;
  if (!study.campaigns.empty()) {
    const double e = empirical_critical_diameter_mm(study.campaigns.front().shield, study.spec.velocity_km_s);
    if (std::isfinite(e)) empirical = e;
  }
  j["empirical_d_c_mm"] = value_or_null(empirical);
  j["series"] = json::array();
  std::vector<std::optional<double>> d50;
  for (std::size_t i = 0; i < study.campaigns.size(); ++i) {
    json runs = json::array();
    double wall = 0, max_err = 0;
    int errors = 0;
    const std::vector<FailureTransitionStudy::Run> none;
    const std::vector<FailureTransitionStudy::Run>& size_runs = study.runs.size() > i ? study.runs[i] : none;
    for (const auto& r : size_runs) {
      const RunOutcome& v = r.verdict;
      errors += v.error;
      wall += r.wall_s;
      if (r.energy_error) max_err = std::max(max_err, *r.energy_error);
      runs.push_back({{"diameter_mm", r.diameter_mm},
                      {"verdict", v.error   ? "error"
                                  : v.fails ? "fails"
                                            : "holds"},
                      {"outcome", r.status == "ok" ? json(r.outcome) : json()},
                      {"error", v.error ? json(v.error_message) : json()},
                      {"wall_s", r.wall_s},
                      {"energy_error", value_or_null(r.energy_error)}});
    }
    const FailureTransition fit = fit_of(size_runs);
    d50.push_back(fit.d50_mm);
    j["series"].push_back({{"size_mm", study.sizes_mm[i]},
                           {"runs", runs},
                           {"errors", errors},
                           {"runs_wall_s", wall},
                           {"max_energy_error", max_err},
                           {"fit", to_json(fit)}});
  }
  const RichardsonEstimate est = richardson_finest(study.sizes_mm, d50);
  std::optional<double> change_pct;
  if (d50.size() >= 2 && d50[d50.size() - 1] && d50[d50.size() - 2])
    change_pct = 100.0 * (*d50[d50.size() - 1] - *d50[d50.size() - 2]) / *d50[d50.size() - 2];
  j["d50_change_finest_pct"] = value_or_null(change_pct);
  j["richardson"] = {{"kind", convergence_kind_name(est.kind)},
                     {"observed_order", value_or_null(est.observed_order)},
                     {"extrapolated", value_or_null(est.extrapolated)},
                     {"gci_fine_pct", value_or_null(est.gci_fine_pct)},
                     {"note", est.note}};
  return j;
}

std::vector<Block> failure_transition_report(const json& doc, const std::string& svg_path, int heading_level) {
  std::vector<Block> out;
  out.push_back(heading(heading_level, "Failure transition against mesh size: " + doc.value("name", std::string("?"))));
  if (!doc.value("description", std::string()).empty()) out.push_back(paragraph(doc["description"].get<std::string>()));
  std::string setup = "Campaign `" + doc.value("campaign", std::string()) + "`";
  for (const json& o : doc.value("overrides", json::array())) setup += " `--set " + o.get<std::string>() + "`";
  double runs_wall = 0;
  for (const json& row : doc.at("series")) runs_wall += json_number(row, "runs_wall_s").value_or(0.0);
  const std::vector<double> ds = doc.value("diameters_mm", std::vector<double>{});
  setup +=
      " at " + format("%g", json_number(doc, "velocity_km_s")) + " km/s, every diameter of " +
      (ds.empty() ? std::string("-") : format("%g", ds.front()) + "–" + format("%g", ds.back())) + " mm (" +
      std::to_string(ds.size()) +
      " diameters) on each mesh size h (projectile: " + doc.value("projectile_mesh", std::string("the shield mesh")) +
      "). " + doc.value("method", std::string()) + ". The runs took " + format("%.1f", runs_wall) + " s of wall time" +
      machine_text(doc.value("machine", json())) + "; this invocation " + format("%.1f", json_number(doc, "wall_s")) +
      " s, " + std::to_string(doc.value("jobs", 1)) + " at a time (stored runs are reused).";
  out.push_back(paragraph(setup));
  Table t;
  t.header = {"h mm",      "runs",   "fail",      "d50 mm", "90% interval mm", "s mm", "d10–d90 mm", "both verdicts mm",
              "reversals", "wall s", "max E err", "errors"};
  for (const json& row : doc.at("series")) {
    const json& f = row["fit"];
    const json& ci = f["d50_interval_90_mm"];
    t.rows.push_back(
        {format("%g", json_number(row, "size_mm")), format("%.0f", json_number(f, "runs")),
         format("%.0f", json_number(f, "failures")), format("%.3f", json_number(f, "d50_mm")),
         format("%.2f", json_number(ci[0])) + "–" + format("%.2f", json_number(ci[1])),
         format("%.3f", json_number(f, "scale_mm")),
         format("%.2f", json_number(f, "d10_mm")) + "–" + format("%.2f", json_number(f, "d90_mm")),
         f["mixed_from_mm"].is_number()
             ? format("%g", json_number(f, "mixed_from_mm")) + "–" + format("%g", json_number(f, "mixed_to_mm"))
             : std::string("-"),
         format("%.0f", json_number(f, "reversals")), format("%.1f", json_number(row, "runs_wall_s")),
         format("%.1e", json_number(row, "max_energy_error")), format("%.0f", json_number(row, "errors"))});
  }
  out.push_back(table_block(t));
  std::vector<std::string> lines;
  for (const json& row : doc.at("series"))
    lines.push_back("h = " + format("%g", json_number(row, "size_mm")) +
                    " mm (F fails, · holds, E error): " + verdict_strip(row["runs"]));
  const json& r = doc.value("richardson", json::object());
  lines.push_back("d50 between the two finest meshes: " + format("%+.1f", json_number(doc, "d50_change_finest_pct")) +
                  " %; sequence " + r.value("kind", std::string("-")) + " (" + r.value("note", std::string()) +
                  "); observed order " + format("%.2f", json_number(r, "observed_order")) + ", Richardson d50 " +
                  format("%.3f", json_number(r, "extrapolated")) + " mm, GCI " +
                  format("%.1f", json_number(r, "gci_fine_pct")) + " %; Christiansen d_c " +
                  format("%.2f", json_number(doc, "empirical_d_c_mm")) + " mm");
  out.push_back(bullets(lines));
  if (!svg_path.empty())
    out.push_back(image("Fitted probability of failure against diameter, per mesh size", svg_path));
  return out;
}

std::string failure_transition_svg(const json& doc) {
  LineChart p;
  p.title = "P(fail) at " + format("%g", json_number(doc, "velocity_km_s")) + " km/s";
  p.x_label = "projectile diameter (mm)";
  p.y_label = "fitted probability of failure";
  LineChart c;
  c.title = "d50 against mesh size";
  c.x_label = "mesh size (mm)";
  c.y_label = "projectile diameter (mm)";
  c.x_log = true;
  Series d50{"d50", {}, {}, false}, lo{"90% interval", {}, {}, true}, hi{"", {}, {}, true};
  const std::vector<double> ds = doc.value("diameters_mm", std::vector<double>{});
  for (const json& row : doc.at("series")) {
    const double h = json_number(row, "size_mm").value_or(NAN);
    c.x_ticks.push_back(h);
    FailureTransition f;
    f.d50_mm = json_number(row["fit"], "d50_mm");
    f.scale_mm = json_number(row["fit"], "scale_mm");
    const json& ci = row["fit"]["d50_interval_90_mm"];
    if (f.d50_mm) d50.points.emplace_back(h, *f.d50_mm);
    if (auto x = json_number(ci[0])) lo.points.emplace_back(h, *x);
    if (auto x = json_number(ci[1])) hi.points.emplace_back(h, *x);
    Series curve{"h = " + format("%g", h) + " mm", {}, {}, false};
    if (f.d50_mm && !ds.empty())
      for (int k = 0; k <= 100; ++k) {
        const double d = ds.front() + (ds.back() - ds.front()) * k / 100.0;
        curve.points.emplace_back(d, failure_probability(f, d));
      }
    p.series.push_back(curve);
  }
  c.series = {d50, lo, hi};
  if (auto e = json_number(doc, "empirical_d_c_mm"))
    c.reference_lines.push_back({*e, "Christiansen " + format("%.2f", *e) + " mm"});
  p.reference_lines.push_back({0.5, "P = 0.5"});
  return render_line_charts({p, c}, 2, "Failure transition against mesh size: " + doc.value("name", std::string()));
}

}  // namespace hvi::study
