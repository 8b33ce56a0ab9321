#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "table.hpp"

namespace hvi::study {

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr int kNumColours = 8;

constexpr double kPanelWidth = 440, kPanelHeight = 320;
constexpr double kLeft = 64, kRight = 40, kTop = 34, kBottom = 48;  // margins inside a panel
constexpr double kLegendWidth = 0;

// An axis: maps data to pixels, linear or log10.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double pixel_lo = 0, pixel_hi = 1;
  double map(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double x = log ? std::log10(v) : v;
    return pixel_lo + (x - a) / (b - a) * (pixel_hi - pixel_lo);
  }
};

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// Nice linear ticks (1, 2, 5 x 10^k) covering [lo, hi]; widens the range to whole ticks.
std::vector<double> linear_ticks(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double pad = std::abs(lo) > 0 ? 0.1 * std::abs(lo) : 1.0;
    lo -= pad, hi += pad;
  }
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (double t = lo; t <= hi + 1e-9 * step; t += step) ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

// Log ticks: the range padded by 5% of its decades on each side; ticks at 1, 2, 5 x 10^k when it
// spans at most three decades, else at the decades only.
std::vector<double> log_ticks(double& lo, double& hi) {
  double a = std::log10(lo), b = std::log10(hi);
  if (b - a < 0.3) a -= 0.15, b += 0.15;  // a single value, or nearly: show a little range around it
  const double pad = 0.05 * (b - a);
  a -= pad, b += pad;
  lo = std::pow(10.0, a), hi = std::pow(10.0, b);
  std::vector<double> ticks;
  const bool fine = b - a <= 3;
  for (double k = std::floor(a); k <= std::ceil(b); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      if (!fine && m != 1.0) continue;
      const double t = m * std::pow(10.0, k);
      if (t >= lo * (1 - 1e-12) && t <= hi * (1 + 1e-12)) ticks.push_back(t);
    }
  return ticks;
}

std::string tick_label(double v) {
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e4 || a < 1e-3) return format("%.0e", v);
  return format("%.4g", v);
}

void text(std::ostringstream& svg, double x, double y, const std::string& s, const char* anchor = "middle",
          int size = 11, const char* extra = "") {
  svg << "<text x=\"" << format("%.1f", x) << "\" y=\"" << format("%.1f", y) << "\" font-size=\"" << size
      << "\" text-anchor=\"" << anchor << "\" " << extra << ">" << xml_escape(s) << "</text>\n";
}

void line_panel(std::ostringstream& svg, const LineChart& chart, double ox, double oy, double panel_height) {
  svg << "<g transform=\"translate(" << format("%.1f", ox) << "," << format("%.1f", oy) << ")\">\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << kPanelWidth << "\" height=\"" << panel_height
      << "\" fill=\"white\" stroke=\"#ccc\"/>\n";
  text(svg, kPanelWidth / 2, 18, chart.title, "middle", 13, "font-weight=\"bold\"");

  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const Series& s : chart.series)
    for (const auto& [x, y] : s.points)
      if (usable(x, chart.x_log) && usable(y, chart.y_log)) {
        xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
      }
  for (const ReferenceLine& r : chart.reference_lines)
    if (usable(r.y, chart.y_log)) ylo = std::min(ylo, r.y), yhi = std::max(yhi, r.y);
  const double plot_w = kPanelWidth - kLeft - kRight - kLegendWidth, plot_h = kPanelHeight - kTop - kBottom;
  if (!(xlo <= xhi) || !(ylo <= yhi)) {
    text(svg, kPanelWidth / 2, kPanelHeight / 2, "no finite values to plot", "middle", 12, "fill=\"#888\"");
    svg << "</g>\n";
    return;
  }
  if (chart.x_log && xhi == xlo) xlo /= 2, xhi *= 2;
  if (chart.y_log && yhi == ylo) ylo /= 2, yhi *= 2;
  std::vector<double> xt = chart.x_log ? log_ticks(xlo, xhi) : linear_ticks(xlo, xhi);
  if (!chart.x_ticks.empty()) {
    xt.clear();
    for (double t : chart.x_ticks)
      if (usable(t, chart.x_log) && t >= xlo && t <= xhi) xt.push_back(t);
  }
  const std::vector<double> yt = chart.y_log ? log_ticks(ylo, yhi) : linear_ticks(ylo, yhi);
  const Axis ax{xlo, xhi, chart.x_log, kLeft, kLeft + plot_w};
  const Axis ay{ylo, yhi, chart.y_log, kTop + plot_h, kTop};

  for (double t : xt) {
    const double px = ax.map(t);
    svg << "<line x1=\"" << format("%.1f", px) << "\" y1=\"" << kTop << "\" x2=\"" << format("%.1f", px) << "\" y2=\""
        << kTop + plot_h << "\" stroke=\"#eee\"/>\n";
    text(svg, px, kTop + plot_h + 14, tick_label(t), "middle", 10);
  }
  for (double t : yt) {
    const double py = ay.map(t);
    svg << "<line x1=\"" << kLeft << "\" y1=\"" << format("%.1f", py) << "\" x2=\"" << kLeft + plot_w << "\" y2=\""
        << format("%.1f", py) << "\" stroke=\"#eee\"/>\n";
    text(svg, kLeft - 4, py + 3, tick_label(t), "end", 10);
  }
  svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << plot_w << "\" height=\"" << plot_h
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
  text(svg, kLeft + plot_w / 2, kPanelHeight - 10, chart.x_label, "middle", 11);
  svg << "<text x=\"14\" y=\"" << format("%.1f", kTop + plot_h / 2) << "\" font-size=\"11\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 14 " << format("%.1f", kTop + plot_h / 2) << ")\">" << xml_escape(chart.y_label)
      << "</text>\n";

  for (std::size_t k = 0; k < chart.reference_lines.size(); ++k) {
    const ReferenceLine& r = chart.reference_lines[k];
    if (!usable(r.y, chart.y_log)) continue;
    const double py = ay.map(r.y);
    svg << "<line x1=\"" << kLeft << "\" y1=\"" << format("%.1f", py) << "\" x2=\"" << kLeft + plot_w << "\" y2=\""
        << format("%.1f", py) << "\" stroke=\"#555\" stroke-dasharray=\"2,3\"/>\n";
    // Labels of nearby lines alternate between the right and the left end so that they do not overprint.
    if (k % 2 == 0) text(svg, kLeft + plot_w - 4, py - 4, r.label, "end", 10, "fill=\"#555\"");
    else text(svg, kLeft + 4, py - 4, r.label, "start", 10, "fill=\"#555\"");
  }

  double legend_y = kPanelHeight + 8;  // the legend sits under the x-axis label
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const Series& s = chart.series[k];
    const char* colour = kColours[k % kNumColours];
    std::string path;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const auto [x, y] = s.points[i];
      if (!usable(x, chart.x_log) || !usable(y, chart.y_log)) continue;
      path += (path.empty() ? "M" : " L") + format("%.1f", ax.map(x)) + "," + format("%.1f", ay.map(y));
    }
    if (!path.empty())
      svg << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.6\""
          << (s.dashed ? " stroke-dasharray=\"5,3\"" : "") << "/>\n";
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const auto [x, y] = s.points[i];
      if (!usable(x, chart.x_log) || !usable(y, chart.y_log)) continue;
      svg << "<circle cx=\"" << format("%.1f", ax.map(x)) << "\" cy=\"" << format("%.1f", ay.map(y))
          << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
      if (i < s.point_labels.size() && !s.point_labels[i].empty())
        text(svg, ax.map(x) + 5, ay.map(y) - 5, s.point_labels[i], "start", 9, "fill=\"#666\"");
    }
    // Legend entry.
    svg << "<line x1=\"" << kLeft + 8 << "\" y1=\"" << format("%.1f", legend_y - 3) << "\" x2=\"" << kLeft + 26
        << "\" y2=\"" << format("%.1f", legend_y - 3) << "\" stroke=\"" << colour << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"5,3\"" : "") << "/>\n";
    text(svg, kLeft + 30, legend_y, s.name, "start", 10);
    legend_y += 13;
  }
  svg << "</g>\n";
}

std::string document(double width, double height, const std::string& title, const std::string& body) {
  width = std::max(width, 8.0 * title.size() + 40);  // room for the title (bold 14 px, ~8 px a character)
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << format("%.0f", width) << "\" height=\""
      << format("%.0f", height) << "\" viewBox=\"0 0 " << format("%.0f", width) << " " << format("%.0f", height)
      << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  text(svg, width / 2, 20, title, "middle", 14, "font-weight=\"bold\"");
  svg << body << "</svg>\n";
  return svg.str();
}

}  // namespace

std::string render_line_charts(const std::vector<LineChart>& charts, int columns, const std::string& title) {
  columns = std::max(1, std::min<int>(columns, static_cast<int>(std::max<std::size_t>(charts.size(), 1))));
  const int rows = static_cast<int>((charts.size() + columns - 1) / columns);
  std::ostringstream body;
  std::size_t legend_rows = 0;
  for (const LineChart& c : charts) legend_rows = std::max(legend_rows, c.series.size());
  const double panel_height = kPanelHeight + 13.0 * legend_rows + 4;
  for (std::size_t i = 0; i < charts.size(); ++i)
    line_panel(body, charts[i], 8 + (i % columns) * (kPanelWidth + 8), 32 + (i / columns) * (panel_height + 8),
               panel_height);
  return document(16 + columns * (kPanelWidth + 8) - 8, 40 + std::max(rows, 1) * (panel_height + 8), title, body.str());
}

std::string render_bar_charts(const std::vector<BarChart>& charts, const std::string& title) {
  constexpr double label_w = 190, bar_w = 300, row_h = 16, head = 40, foot = 40;
  std::size_t rows = 0;
  for (const BarChart& c : charts) rows = std::max(rows, c.categories.size());
  const double panel_w = label_w + bar_w + 30, panel_h = head + rows * row_h + foot;
  std::ostringstream svg;
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const BarChart& c = charts[k];
    const double ox = 8 + k * (panel_w + 8), oy = 32;
    svg << "<g transform=\"translate(" << format("%.1f", ox) << "," << format("%.1f", oy) << ")\">\n";
    svg << "<rect x=\"0\" y=\"0\" width=\"" << panel_w << "\" height=\"" << panel_h
        << "\" fill=\"white\" stroke=\"#ccc\"/>\n";
    text(svg, panel_w / 2, 18, c.title, "middle", 13, "font-weight=\"bold\"");
    double lo = 0, hi = 0;
    for (const auto& v : c.values)
      if (v && std::isfinite(*v)) lo = std::min(lo, *v), hi = std::max(hi, *v);
    if (hi - lo <= 0) hi = lo + 1;
    const std::vector<double> ticks = linear_ticks(lo, hi);
    const Axis ax{lo, hi, false, label_w, label_w + bar_w};
    const double y0 = head, y1 = head + c.categories.size() * row_h;
    for (double t : ticks) {
      const double px = ax.map(t);
      svg << "<line x1=\"" << format("%.1f", px) << "\" y1=\"" << y0 << "\" x2=\"" << format("%.1f", px) << "\" y2=\""
          << y1 << "\" stroke=\"" << (t == 0 ? "#444" : "#eee") << "\"/>\n";
      text(svg, px, y1 + 14, tick_label(t), "middle", 10);
    }
    text(svg, label_w + bar_w / 2, y1 + 30, c.x_label, "middle", 11);
    for (std::size_t i = 0; i < c.categories.size(); ++i) {
      const double y = head + i * row_h;
      text(svg, label_w - 6, y + row_h - 4, c.categories[i], "end", 10);
      const int group = i < c.groups.size() ? c.groups[i] : 0;
      if (!c.values[i] || !std::isfinite(*c.values[i])) {
        text(svg, ax.map(0) + 4, y + row_h - 4, "n/a (run in error)", "start", 10, "fill=\"#888\"");
        continue;
      }
      const double a = ax.map(std::min(0.0, *c.values[i])), b = ax.map(std::max(0.0, *c.values[i]));
      svg << "<rect x=\"" << format("%.1f", a) << "\" y=\"" << format("%.1f", y + 2) << "\" width=\""
          << format("%.1f", std::max(b - a, 0.5)) << "\" height=\"" << row_h - 4 << "\" fill=\""
          << kColours[((group % kNumColours) + kNumColours) % kNumColours] << "\"/>\n";
      text(svg, b + 3, y + row_h - 4, format("%+.2f", *c.values[i]), "start", 9, "fill=\"#444\"");
    }
    svg << "</g>\n";
  }
  return document(16 + charts.size() * (panel_w + 8) - 8, 40 + panel_h, title, svg.str());
}

}  // namespace hvi::study
