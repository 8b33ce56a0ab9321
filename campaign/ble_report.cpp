#include "ble_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "xml_escape.hpp"

namespace hvi {
namespace {

using nlohmann::json;

std::string number_or_dash(const std::optional<double>& x, const char* fmt = "%.3f") {
  if (!x) return "-";
  char text[32];
  std::snprintf(text, sizeof text, fmt, *x);
  return text;
}

// A round axis top: 1, 2 or 5 times a power of ten at or above x.
double nice_ceiling(double x) {
  if (!(x > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x) return m * p;
  return 10 * p;
}

// "4.2000 -> no_failure (changed)"; "-" when the end has not run at the finer mesh.
std::string mesh_check_end_text(const BleMeshCheck& check, BracketEnd end) {
  for (const BleMeshCheckEnd& e : check.ends) {
    if (e.end != end) continue;
    char text[128];
    const std::string outcome = e.run.status == RunStatus::ok && e.run.outcome != Outcome::none
                                    ? std::string(to_string(e.run.outcome))
                                    : "error";
    std::snprintf(text, sizeof text, "%.4f -> %s%s", e.run.diameter_mm, outcome.c_str(),
                  !e.verdict_changed   ? ""
                  : *e.verdict_changed ? " (changed)"
                                       : " (same)");
    return text;
  }
  return "-";
}

// The mesh check: per velocity both bracket ends at the finer shield mesh and whether d_c moves.
std::string mesh_check_table(const BleCurve& curve) {
  std::ostringstream out;
  char line[512];
  bool header = false;
  for (const BleVelocity& v : curve.velocities) {
    if (!v.mesh_check) continue;
    if (!header) {
      out << "\nmesh check: bracket ends rerun at shield " << v.mesh_check->shield_mesh_mm << " mm, projectile "
          << v.mesh_check->projectile_mesh << "\n";
      std::snprintf(line, sizeof line, "%8s  %-32s  %-32s  %s\n", "V km/s", "d_no_fail mm -> outcome",
                    "d_fail mm -> outcome", "mesh_sensitive");
      out << line;
      header = true;
    }
    const std::optional<bool>& sensitive = v.mesh_check->mesh_sensitive;
    std::snprintf(line, sizeof line, "%8.2f  %-32s  %-32s  %s\n", v.velocity_km_s,
                  mesh_check_end_text(*v.mesh_check, BracketEnd::no_fail).c_str(),
                  mesh_check_end_text(*v.mesh_check, BracketEnd::fail).c_str(),
                  !sensitive   ? "-"
                  : *sensitive ? "yes: d_c moves with the mesh"
                               : "no");
    out << line;
  }
  return out.str();
}

// The transition scan: per velocity d50 and its interval, the 10-90% width and the zone where the
// verdicts mix, fitted to every run at the velocity (failure_transition.hpp).
std::string transition_table(const BleCurve& curve) {
  std::ostringstream out;
  const json& scan = curve.transition_scan;
  out << "\ntransition scan: " << scan.value("points", 0) << " diameters over d_c ± "
      << scan.value("half_width_pct", 0.0)
      << "% per velocity; d50 (P(fail) = 1/2) fitted to every run at the velocity, the search's and the scan's\n";
  char line[512];
  std::snprintf(line, sizeof line, "%8s  %9s  %17s  %9s  %7s  %13s  %13s  %4s  %4s  %s\n", "V km/s", "d50 mm",
                "90% interval mm", "emp. mm", "diff %", "d10-d90 mm", "mixed mm", "rev", "runs", "notes");
  out << line;
  const auto range = [](const std::optional<double>& a, const std::optional<double>& b) {
    return a && b ? number_or_dash(a) + "-" + number_or_dash(b) : std::string("-");
  };
  for (const BleVelocity& v : curve.velocities) {
    if (!v.transition) continue;
    const BleTransition& t = *v.transition;
    const FailureTransition& f = t.fit;
    std::string notes = t.grid_mm.empty() ? "no d_c: no grid" : !t.complete ? "scan incomplete" : "";
    if (t.covers_transition == false) notes += "the mixed zone may extend beyond the grid (widen half_width_pct)";
    if (!f.note.empty()) notes += (notes.empty() ? "" : "; ") + f.note;
    std::snprintf(line, sizeof line, "%8.2f  %9s  %17s  %9s  %7s  %13s  %13s  %4d  %4d  ", v.velocity_km_s,
                  number_or_dash(f.d50_mm).c_str(), range(f.d50_low_mm, f.d50_high_mm).c_str(),
                  number_or_dash(v.empirical_d_c_mm).c_str(), number_or_dash(t.d50_vs_empirical_pct, "%+.1f").c_str(),
                  range(f.d10_mm, f.d90_mm).c_str(), range(f.mixed_from_mm, f.mixed_to_mm).c_str(), f.reversals,
                  f.runs);
    out << line << notes << "\n";
  }
  return out.str();
}

}  // namespace

std::string ble_table(const BleCurve& curve) {
  std::ostringstream out;
  out << "campaign " << curve.campaign_id << " (" << curve.name << ", shield " << curve.shield
      << "): " << to_string(curve.state) << "\n";
  out << "empirical: " << curve.empirical_curve << "\n";
  // The mesh behind every run, so the curve is read with it (mesh_rule.hpp).
  if (curve.shield_mesh_mm.is_number())
    out << "mesh: shield " << curve.shield_mesh_mm.get<double>() << " mm, projectile " << curve.projectile_mesh << "\n";
  else out << "mesh: not recorded (a campaign stored before the shield-mesh rule)\n";
  out << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%8s  %9s  %21s  %9s  %7s  %4s  %8s  %8s  %s\n", "V km/s", "d_c mm", "bracket mm",
                "emp. mm", "diff %", "runs", "wall s", "max dE", "state / anomalies");
  out << line;
  for (const BleVelocity& v : curve.velocities) {
    std::string bracket = "[";  // appended, not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that form
    bracket += number_or_dash(v.d_no_fail_mm);
    bracket += ", ";
    bracket += number_or_dash(v.d_fail_mm);
    bracket += "]";
    std::string notes = to_string(v.state);
    for (const BleAnomaly& a : v.anomalies) notes += "; " + a.kind + ": " + a.message;
    // The fixed columns fit the buffer; the notes (anomaly messages) can be long and go after it.
    std::snprintf(line, sizeof line, "%8.2f  %9s  %21s  %9s  %7s  %4d  %8.1f  %8.1e  ", v.velocity_km_s,
                  number_or_dash(v.d_c_mm).c_str(), bracket.c_str(), number_or_dash(v.empirical_d_c_mm).c_str(),
                  number_or_dash(v.d_c_vs_empirical_pct, "%+.1f").c_str(), v.runs, v.wall_s, v.max_energy_error);
    out << line << notes << "\n";
  }
  std::snprintf(line, sizeof line, "\n%d runs, %.1f s of solver wall time\n", curve.runs, curve.run_wall_s);
  out << line;
  if (curve.mesh_check) out << mesh_check_table(curve);
  if (!curve.transition_scan.is_null()) out << transition_table(curve);
  return out.str();
}

std::string ble_plot_svg(const BleCurve& curve) {
  const double width = 720, height = 460, left = 70, right = 170, top = 40, bottom = 60;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double v_max = 0, d_max = 0;
  for (const auto& [v, d] : curve.empirical_curve_points) {
    v_max = std::max(v_max, v);
    d_max = std::max(d_max, d);
  }
  for (const BleVelocity& v : curve.velocities) {
    v_max = std::max(v_max, v.velocity_km_s);
    for (const BleEvaluation& e : v.evaluations) d_max = std::max(d_max, e.diameter_mm);
    if (v.transition)
      for (const BleEvaluation& e : v.transition->runs) d_max = std::max(d_max, e.diameter_mm);
  }
  v_max = std::ceil(v_max + 1.0);
  d_max = nice_ceiling(1.05 * d_max);
  auto X = [&](double v) { return left + plot_w * v / v_max; };
  auto Y = [&](double d) { return top + plot_h * (1.0 - d / d_max); };

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<title>Ballistic limit: " << xml_escape(curve.name) << "</title>\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">Ballistic limit curve: " << xml_escape(curve.name)
    << " (campaign " << curve.campaign_id << ", " << xml_escape(to_string(curve.state)) << ")</text>\n";
  // Axes and grid.
  s << "<g stroke=\"#ccc\" stroke-width=\"1\">\n";
  for (int i = 0; i <= static_cast<int>(v_max); ++i)
    s << "<line x1=\"" << X(i) << "\" y1=\"" << top << "\" x2=\"" << X(i) << "\" y2=\"" << top + plot_h << "\"/>\n";
  for (int i = 0; i <= 10; ++i)
    s << "<line x1=\"" << left << "\" y1=\"" << Y(d_max * i / 10) << "\" x2=\"" << left + plot_w << "\" y2=\""
      << Y(d_max * i / 10) << "\"/>\n";
  s << "</g>\n<g fill=\"black\">\n";
  for (int i = 0; i <= static_cast<int>(v_max); i += 2)
    s << "<text x=\"" << X(i) << "\" y=\"" << top + plot_h + 18 << "\" text-anchor=\"middle\">" << i << "</text>\n";
  for (int i = 0; i <= 10; i += 2)
    s << "<text x=\"" << left - 8 << "\" y=\"" << Y(d_max * i / 10) + 4 << "\" text-anchor=\"end\">" << d_max * i / 10
      << "</text>\n";
  s << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 18
    << "\" text-anchor=\"middle\">impact velocity (km/s)</text>\n";
  s << "<text transform=\"translate(20 " << top + plot_h / 2
    << ") rotate(-90)\" text-anchor=\"middle\">projectile diameter (mm)</text>\n";
  s << "</g>\n<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Empirical curve.
  if (!curve.empirical_curve_points.empty()) {
    s << "<polyline id=\"empirical\" fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\" points=\"";
    for (const auto& [v, d] : curve.empirical_curve_points) s << X(v) << "," << Y(d) << " ";
    s << "\"/>\n";
  }
  // Runs, brackets and d_c.
  s << "<g id=\"simulated\">\n";
  for (const BleVelocity& v : curve.velocities) {
    const double vel = v.velocity_km_s;
    for (const BleEvaluation& e : v.evaluations) {
      const double x = X(vel), y = Y(e.diameter_mm);
      if (e.status != RunStatus::ok || e.outcome == Outcome::error || e.outcome == Outcome::none)
        s << "<path class=\"run error\" d=\"M" << x - 4 << "," << y - 4 << " l8,8 m0,-8 l-8,8\" stroke=\"#888\"/>\n";
      else if (e.outcome == Outcome::no_failure)
        s << "<circle class=\"run held\" cx=\"" << x << "\" cy=\"" << y
          << "\" r=\"3.5\" fill=\"white\" stroke=\"#2a9d2a\" stroke-width=\"1.5\"/>\n";
      else s << "<circle class=\"run failed\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"3.5\" fill=\"#d62728\"/>\n";
    }
    // The mesh check's runs beside the bracket, as diamonds (the runs' colours).
    if (v.mesh_check)
      for (const BleMeshCheckEnd& e : v.mesh_check->ends) {
        const double x = X(vel) + 16, y = Y(e.run.diameter_mm);
        const bool ok =
            e.run.status == RunStatus::ok && e.run.outcome != Outcome::error && e.run.outcome != Outcome::none;
        const bool held = ok && e.run.outcome == Outcome::no_failure;
        s << "<path class=\"run mesh-check\" d=\"M" << x << "," << y - 4 << " l4,4 l-4,4 l-4,-4 z\" fill=\""
          << (!ok    ? "#888"
              : held ? "white"
                     : "#d62728")
          << "\" stroke=\"" << (held ? "#2a9d2a" : "#555") << "\"/>\n";
      }
    // The transition scan's runs left of the bracket (smaller, the runs' colours), and d50 with its
    // 90% interval as a purple bar.
    if (v.transition) {
      for (const BleEvaluation& e : v.transition->runs) {
        const double x = X(vel) - 12, y = Y(e.diameter_mm);
        if (e.status != RunStatus::ok || e.outcome == Outcome::error || e.outcome == Outcome::none)
          s << "<path class=\"run scan error\" d=\"M" << x - 3 << "," << y - 3
            << " l6,6 m0,-6 l-6,6\" stroke=\"#888\"/>\n";
        else if (e.outcome == Outcome::no_failure)
          s << "<circle class=\"run scan held\" cx=\"" << x << "\" cy=\"" << y
            << "\" r=\"2.5\" fill=\"white\" stroke=\"#2a9d2a\" stroke-width=\"1.2\"/>\n";
        else
          s << "<circle class=\"run scan failed\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"2.5\" fill=\"#d62728\"/>\n";
      }
      const FailureTransition& f = v.transition->fit;
      if (f.d50_low_mm && f.d50_high_mm)
        s << "<path class=\"d50-interval\" d=\"M" << X(vel) - 20 << "," << Y(*f.d50_high_mm) << " V" << Y(*f.d50_low_mm)
          << "\" stroke=\"#7b3fa0\" stroke-width=\"2\"/>\n";
      if (f.d50_mm)
        s << "<circle class=\"d50\" cx=\"" << X(vel) - 20 << "\" cy=\"" << Y(*f.d50_mm)
          << "\" r=\"4\" fill=\"#7b3fa0\"/>\n";
    }
    if (v.d_no_fail_mm && v.d_fail_mm)
      s << "<rect class=\"bracket\" x=\"" << X(vel) + 6 << "\" y=\"" << Y(*v.d_fail_mm) << "\" width=\"5\" height=\""
        << std::max(1.0, Y(*v.d_no_fail_mm) - Y(*v.d_fail_mm)) << "\" fill=\"#333\"/>\n";
    if (v.d_c_mm)
      s << "<path class=\"dc\" d=\"M" << X(vel) - 6 << "," << Y(*v.d_c_mm)
        << " h23\" stroke=\"black\" stroke-width=\"2\"/>\n";
  }
  s << "</g>\n";
  // Legend.
  const double lx = left + plot_w + 15;
  s << "<g font-size=\"11\">\n";
  s << "<line x1=\"" << lx << "\" y1=\"" << top + 10 << "\" x2=\"" << lx + 20 << "\" y2=\"" << top + 10
    << "\" stroke=\"#1f5fbf\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 14 << "\">empirical d_c</text>\n";
  s << "<rect x=\"" << lx + 8 << "\" y=\"" << top + 24 << "\" width=\"5\" height=\"14\" fill=\"#333\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 35 << "\">simulated bracket</text>\n";
  s << "<path d=\"M" << lx << "," << top + 52 << " h20\" stroke=\"black\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 56 << "\">simulated d_c</text>\n";
  s << "<circle cx=\"" << lx + 10 << "\" cy=\"" << top + 72 << "\" r=\"3.5\" fill=\"#d62728\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 76 << "\">run: failed</text>\n";
  s << "<circle cx=\"" << lx + 10 << "\" cy=\"" << top + 92
    << "\" r=\"3.5\" fill=\"white\" stroke=\"#2a9d2a\" stroke-width=\"1.5\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 96 << "\">run: held</text>\n";
  s << "<path d=\"M" << lx + 6 << "," << top + 108 << " l8,8 m0,-8 l-8,8\" stroke=\"#888\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 116 << "\">run: error</text>\n";
  if (curve.mesh_check)
    s << "<path d=\"M" << lx + 10 << "," << top + 128 << " l4,4 l-4,4 l-4,-4 z\" fill=\"white\" stroke=\"#555\"/>"
      << "<text x=\"" << lx + 26 << "\" y=\"" << top + 136 << "\">run at mesh / 2</text>\n";
  if (!curve.transition_scan.is_null()) {
    const double y = top + (curve.mesh_check ? 152 : 132);  // below the mesh check's entry, if any
    s << "<path d=\"M" << lx + 10 << "," << y - 8 << " v16\" stroke=\"#7b3fa0\" stroke-width=\"2\"/>"
      << "<circle cx=\"" << lx + 10 << "\" cy=\"" << y << "\" r=\"4\" fill=\"#7b3fa0\"/>"
      << "<text x=\"" << lx + 26 << "\" y=\"" << y + 4 << "\">d50, 90% interval</text>\n";
  }
  s << "</g>\n</svg>\n";
  return s.str();
}

}  // namespace hvi
