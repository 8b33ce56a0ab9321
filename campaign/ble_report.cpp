#include "ble_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "xml_escape.hpp"

namespace hvi {
namespace {

using nlohmann::json;

std::string number_or_dash(const json& x, const char* fmt = "%.3f") {
  if (!x.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, fmt, x.get<double>());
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

}  // namespace

std::string ble_table(const json& doc) {
  std::ostringstream out;
  out << "campaign " << doc.value("campaign_id", 0) << " (" << doc.value("name", "") << ", shield "
      << doc.value("shield", "") << "): " << doc.value("state", "") << "\n";
  out << "empirical: " << doc.value("empirical_curve", "") << "\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "%8s  %9s  %21s  %9s  %7s  %4s  %8s  %8s  %s\n", "V km/s", "d_c mm", "bracket mm",
                "emp. mm", "diff %", "runs", "wall s", "max dE", "state / anomalies");
  out << line;
  for (const json& v : doc.value("velocities", json::array())) {
    std::string bracket = "[";  // appended, not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that form
    bracket += number_or_dash(v.value("d_no_fail_mm", json()));
    bracket += ", ";
    bracket += number_or_dash(v.value("d_fail_mm", json()));
    bracket += "]";
    std::string notes = v.value("state", "");
    for (const json& a : v.value("anomalies", json::array())) notes += "; " + a.value("kind", "") + ": " + a.value("message", "");
    // The fixed columns fit the buffer; the notes (anomaly messages) can be long and go after it.
    std::snprintf(line, sizeof line, "%8.2f  %9s  %21s  %9s  %7s  %4d  %8.1f  %8.1e  ", v.value("velocity_km_s", 0.0),
                  number_or_dash(v.value("d_c_mm", json())).c_str(), bracket.c_str(),
                  number_or_dash(v.value("empirical_d_c_mm", json())).c_str(),
                  number_or_dash(v.value("d_c_vs_empirical_pct", json()), "%+.1f").c_str(), v.value("runs", 0),
                  v.value("wall_s", 0.0), v.value("max_energy_error", 0.0));
    out << line << notes << "\n";
  }
  std::snprintf(line, sizeof line, "\n%d runs, %.1f s of solver wall time\n", doc.value("runs", 0), doc.value("run_wall_s", 0.0));
  out << line;
  return out.str();
}

std::string ble_plot_svg(const json& doc) {
  const double width = 720, height = 460, left = 70, right = 170, top = 40, bottom = 60;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  const json velocities = doc.value("velocities", json::array());
  const json curve = doc.value("empirical_curve_points", json::array());
  double v_max = 0, d_max = 0;
  for (const json& p : curve) {
    v_max = std::max(v_max, p[0].get<double>());
    d_max = std::max(d_max, p[1].get<double>());
  }
  for (const json& v : velocities) {
    v_max = std::max(v_max, v.value("velocity_km_s", 0.0));
    for (const json& e : v.value("evaluations", json::array())) d_max = std::max(d_max, e.value("diameter_mm", 0.0));
  }
  v_max = std::ceil(v_max + 1.0);
  d_max = nice_ceiling(1.05 * d_max);
  auto X = [&](double v) { return left + plot_w * v / v_max; };
  auto Y = [&](double d) { return top + plot_h * (1.0 - d / d_max); };

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<title>Ballistic limit: " << xml_escape(doc.value("name", "")) << "</title>\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">Ballistic limit curve: " << xml_escape(doc.value("name", ""))
    << " (campaign " << doc.value("campaign_id", 0) << ", " << xml_escape(doc.value("state", "")) << ")</text>\n";
  // Axes and grid.
  s << "<g stroke=\"#ccc\" stroke-width=\"1\">\n";
  for (int i = 0; i <= static_cast<int>(v_max); ++i)
    s << "<line x1=\"" << X(i) << "\" y1=\"" << top << "\" x2=\"" << X(i) << "\" y2=\"" << top + plot_h << "\"/>\n";
  for (int i = 0; i <= 10; ++i)
    s << "<line x1=\"" << left << "\" y1=\"" << Y(d_max * i / 10) << "\" x2=\"" << left + plot_w << "\" y2=\"" << Y(d_max * i / 10) << "\"/>\n";
  s << "</g>\n<g fill=\"black\">\n";
  for (int i = 0; i <= static_cast<int>(v_max); i += 2)
    s << "<text x=\"" << X(i) << "\" y=\"" << top + plot_h + 18 << "\" text-anchor=\"middle\">" << i << "</text>\n";
  for (int i = 0; i <= 10; i += 2)
    s << "<text x=\"" << left - 8 << "\" y=\"" << Y(d_max * i / 10) + 4 << "\" text-anchor=\"end\">" << d_max * i / 10 << "</text>\n";
  s << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 18 << "\" text-anchor=\"middle\">impact velocity (km/s)</text>\n";
  s << "<text transform=\"translate(20 " << top + plot_h / 2 << ") rotate(-90)\" text-anchor=\"middle\">projectile diameter (mm)</text>\n";
  s << "</g>\n<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Empirical curve.
  if (!curve.empty()) {
    s << "<polyline id=\"empirical\" fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\" points=\"";
    for (const json& p : curve) s << X(p[0].get<double>()) << "," << Y(p[1].get<double>()) << " ";
    s << "\"/>\n";
  }
  // Runs, brackets and d_c.
  s << "<g id=\"simulated\">\n";
  for (const json& v : velocities) {
    const double vel = v.value("velocity_km_s", 0.0);
    for (const json& e : v.value("evaluations", json::array())) {
      const double x = X(vel), y = Y(e.value("diameter_mm", 0.0));
      const std::string outcome = e.value("outcome", json()).is_string() ? e["outcome"].get<std::string>() : "";
      if (e.value("status", "") != "ok" || outcome == "error" || outcome.empty())
        s << "<path class=\"run error\" d=\"M" << x - 4 << "," << y - 4 << " l8,8 m0,-8 l-8,8\" stroke=\"#888\"/>\n";
      else if (outcome == "no_failure")
        s << "<circle class=\"run held\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"3.5\" fill=\"white\" stroke=\"#2a9d2a\" stroke-width=\"1.5\"/>\n";
      else
        s << "<circle class=\"run failed\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"3.5\" fill=\"#d62728\"/>\n";
    }
    const json lo = v.value("d_no_fail_mm", json()), hi = v.value("d_fail_mm", json());
    if (lo.is_number() && hi.is_number())
      s << "<rect class=\"bracket\" x=\"" << X(vel) + 6 << "\" y=\"" << Y(hi.get<double>()) << "\" width=\"5\" height=\""
        << std::max(1.0, Y(lo.get<double>()) - Y(hi.get<double>())) << "\" fill=\"#333\"/>\n";
    const json dc = v.value("d_c_mm", json());
    if (dc.is_number())
      s << "<path class=\"dc\" d=\"M" << X(vel) - 6 << "," << Y(dc.get<double>()) << " h23\" stroke=\"black\" stroke-width=\"2\"/>\n";
  }
  s << "</g>\n";
  // Legend.
  const double lx = left + plot_w + 15;
  s << "<g font-size=\"11\">\n";
  s << "<line x1=\"" << lx << "\" y1=\"" << top + 10 << "\" x2=\"" << lx + 20 << "\" y2=\"" << top + 10 << "\" stroke=\"#1f5fbf\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 14 << "\">empirical d_c</text>\n";
  s << "<rect x=\"" << lx + 8 << "\" y=\"" << top + 24 << "\" width=\"5\" height=\"14\" fill=\"#333\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 35 << "\">simulated bracket</text>\n";
  s << "<path d=\"M" << lx << "," << top + 52 << " h20\" stroke=\"black\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 56 << "\">simulated d_c</text>\n";
  s << "<circle cx=\"" << lx + 10 << "\" cy=\"" << top + 72 << "\" r=\"3.5\" fill=\"#d62728\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 76 << "\">run: failed</text>\n";
  s << "<circle cx=\"" << lx + 10 << "\" cy=\"" << top + 92 << "\" r=\"3.5\" fill=\"white\" stroke=\"#2a9d2a\" stroke-width=\"1.5\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 96 << "\">run: held</text>\n";
  s << "<path d=\"M" << lx + 6 << "," << top + 108 << " l8,8 m0,-8 l-8,8\" stroke=\"#888\"/>"
    << "<text x=\"" << lx + 26 << "\" y=\"" << top + 116 << "\">run: error</text>\n";
  s << "</g>\n</svg>\n";
  return s.str();
}

}  // namespace hvi
