#include "failure_transition.hpp"

#include <algorithm>
#include <cmath>

#include "json_values.hpp"
#include "table.hpp"  // format

namespace hvi {

namespace {

// z of a two-sided 90% interval, and ln 9: the 10%–90% half-width of a logistic in units of s.
constexpr double kZ90 = 1.6448536269514722;
const double kLn9 = std::log(9.0);

double log_likelihood(const std::vector<TransitionPoint>& pts, double mean, double a, double b) {
  double ll = 0;
  for (const TransitionPoint& p : pts) {
    const double eta = a + b * (p.diameter_mm - mean);
    // ln p = -ln(1 + e^-eta), ln(1 - p) = -ln(1 + e^eta), each in its overflow-free form.
    const double t = p.fails ? -eta : eta;
    ll -= t > 0 ? t + std::log1p(std::exp(-t)) : std::log1p(std::exp(t));
  }
  return ll;
}

}  // namespace

FailureTransition fit_failure_transition(std::vector<TransitionPoint> points) {
  FailureTransition fit;
  fit.runs = static_cast<int>(points.size());
  // Holds before failures at one diameter, so a tie is not counted as a reversal.
  std::sort(points.begin(), points.end(), [](const TransitionPoint& x, const TransitionPoint& y) {
    return x.diameter_mm != y.diameter_mm ? x.diameter_mm < y.diameter_mm : (!x.fails && y.fails);
  });
  double max_hold = -INFINITY, min_fail = INFINITY, mean = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TransitionPoint& p = points[i];
    fit.failures += p.fails;
    if (p.fails) min_fail = std::min(min_fail, p.diameter_mm);
    else max_hold = std::max(max_hold, p.diameter_mm);
    if (i > 0 && points[i - 1].fails && !p.fails) ++fit.reversals;
    mean += p.diameter_mm;
  }
  if (fit.failures == 0 || fit.failures == fit.runs) {
    fit.note = fit.runs == 0 ? "no runs" : fit.failures == 0 ? "every diameter held" : "every diameter failed";
    return fit;
  }
  mean /= fit.runs;
  if (max_hold <= min_fail) {
    // Separated: the likelihood grows without bound as the curve steepens to a step at the edge.
    fit.step = true;
    fit.scale_mm = 0.0;
    fit.d50_mm = 0.5 * (max_hold + min_fail);
    fit.d50_low_mm = fit.d10_mm = max_hold;
    fit.d50_high_mm = fit.d90_mm = min_fail;
    fit.note = "a step: every hold lies below every failure (edge " + format("%.4g", max_hold) + "–" +
               format("%.4g", min_fail) + " mm)";
    return fit;
  }
  fit.mixed_from_mm = min_fail;
  fit.mixed_to_mm = max_hold;

  // Newton–Raphson in centred coordinates x = d - mean (the Fisher matrix stays well conditioned).
  // Start from the line through the mixed zone's ends, which has the right sign and scale.
  double a = 0, b = 4.0 / std::max(max_hold - min_fail, 1e-6);
  a = -b * (0.5 * (max_hold + min_fail) - mean);
  double ll = log_likelihood(points, mean, a, b);
  double i00 = 0, i01 = 0, i11 = 0;  // Fisher information at (a, b)
  for (int iter = 0; iter < 200; ++iter) {
    double g0 = 0, g1 = 0;
    i00 = i01 = i11 = 0;
    for (const TransitionPoint& p : points) {
      const double x = p.diameter_mm - mean;
      const double prob = 1.0 / (1.0 + std::exp(-(a + b * x)));
      const double r = (p.fails ? 1.0 : 0.0) - prob, w = prob * (1.0 - prob);
      g0 += r;
      g1 += r * x;
      i00 += w;
      i01 += w * x;
      i11 += w * x * x;
    }
    const double det = i00 * i11 - i01 * i01;
    if (!(det > 0)) break;
    double da = (i11 * g0 - i01 * g1) / det, db = (i00 * g1 - i01 * g0) / det;
    // Step halving: a Newton step on a concave function can overshoot far from the maximum.
    double ll_new = log_likelihood(points, mean, a + da, b + db);
    for (int h = 0; h < 40 && ll_new < ll; ++h) {
      da *= 0.5;
      db *= 0.5;
      ll_new = log_likelihood(points, mean, a + da, b + db);
    }
    if (ll_new < ll) break;
    a += da;
    b += db;
    const bool converged = std::abs(ll_new - ll) < 1e-12 && std::abs(da) < 1e-10 && std::abs(db) < 1e-10 * (1 + b);
    ll = ll_new;
    if (converged) break;
  }
  if (!(b > 0)) {
    fit.note = "failure does not become more likely with the diameter on these runs";
    return fit;
  }
  const double x50 = -a / b, d50 = x50 + mean;
  // A 50 % point outside the diameters run is the fit's extrapolation of a nearly flat curve (an
  // isolated failure among holds: P ~ 1/n everywhere, b -> 0, d50 -> infinity), not a place the
  // runs located: no d50.
  const double lowest = points.front().diameter_mm, highest = points.back().diameter_mm;
  if (!(d50 >= lowest && d50 <= highest)) {
    fit.note = "the runs do not locate a transition: the fitted 50 % point (" + format("%.4g", d50) +
               " mm) lies outside the diameters run (" + format("%.4g", lowest) + "–" + format("%.4g", highest) +
               " mm)";
    return fit;
  }
  fit.d50_mm = d50;
  fit.scale_mm = 1.0 / b;
  fit.d10_mm = *fit.d50_mm - kLn9 / b;
  fit.d90_mm = *fit.d50_mm + kLn9 / b;
  const double det = i00 * i11 - i01 * i01;
  if (det > 0) {
    const double var_a = i11 / det, var_b = i00 / det, cov = -i01 / det;
    const double var50 = (var_a + 2 * x50 * cov + x50 * x50 * var_b) / (b * b);
    if (var50 >= 0) {
      fit.d50_low_mm = *fit.d50_mm - kZ90 * std::sqrt(var50);
      fit.d50_high_mm = *fit.d50_mm + kZ90 * std::sqrt(var50);
    }
  }
  fit.note = "logistic maximum likelihood over " + std::to_string(fit.runs) + " runs; both verdicts from " +
             format("%.4g", min_fail) + " to " + format("%.4g", max_hold) + " mm, " + std::to_string(fit.reversals) +
             (fit.reversals == 1 ? " reversal" : " reversals");
  return fit;
}

double failure_probability(const FailureTransition& fit, double diameter_mm) {
  if (!fit.d50_mm || !fit.scale_mm) return NAN;
  if (*fit.scale_mm == 0) return diameter_mm < *fit.d50_mm ? 0.0 : diameter_mm > *fit.d50_mm ? 1.0 : 0.5;
  return 1.0 / (1.0 + std::exp(-(diameter_mm - *fit.d50_mm) / *fit.scale_mm));
}

nlohmann::json to_json(const FailureTransition& f) {
  return {{"runs", f.runs},
          {"failures", f.failures},
          {"d50_mm", value_or_null(f.d50_mm)},
          {"d50_interval_90_mm", {value_or_null(f.d50_low_mm), value_or_null(f.d50_high_mm)}},
          {"scale_mm", value_or_null(f.scale_mm)},
          {"d10_mm", value_or_null(f.d10_mm)},
          {"d90_mm", value_or_null(f.d90_mm)},
          {"mixed_from_mm", value_or_null(f.mixed_from_mm)},
          {"mixed_to_mm", value_or_null(f.mixed_to_mm)},
          {"reversals", f.reversals},
          {"step", f.step},
          {"note", f.note}};
}

}  // namespace hvi
