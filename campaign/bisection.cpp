#include "bisection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hvi {

namespace {

// Diameters are requested on this grid so that a stored run's inputs compare equal to a new
// request (SPEC §6: reuse of runs with identical inputs); far below any useful tolerance.
constexpr double diameter_grid_mm = 1e-4;

std::string mm(double d) {
  std::ostringstream s;
  s << d << " mm";
  return s.str();
}

}  // namespace

std::string bisection_params_problem(const BisectionParams& p) {
  std::ostringstream why;
  if (!(p.d_lo_mm > 0.0)) why << "d_lo_mm must be > 0 (got " << p.d_lo_mm << ")";
  else if (!(p.d_hi_mm > p.d_lo_mm)) why << "d_hi_mm must be > d_lo_mm = " << p.d_lo_mm << " (got " << p.d_hi_mm << ")";
  else if (!(p.tolerance_mm >= 10.0 * diameter_grid_mm && p.tolerance_mm < p.d_hi_mm - p.d_lo_mm))
    why << "tolerance_mm must be in [" << 10.0 * diameter_grid_mm << ", d_hi_mm - d_lo_mm) (got " << p.tolerance_mm
        << ")";
  else if (!(p.probe_growth >= 1.01 && p.probe_growth <= 10.0))
    why << "probe_growth must be in [1.01, 10] (got " << p.probe_growth << ")";
  else if (!std::isnan(p.estimate_mm) && !(p.estimate_mm > 0.0 && std::isfinite(p.estimate_mm)))
    why << "estimate_mm must be > 0 or NaN for none (got " << p.estimate_mm << ")";
  else if (p.max_retries < 0) why << "max_retries must be >= 0 (got " << p.max_retries << ")";
  else if (p.max_runs < 2) why << "max_runs must be >= 2 (got " << p.max_runs << ")";
  return why.str();
}

const char* anomaly_name(AnomalyKind kind) {
  switch (kind) {
    case AnomalyKind::non_monotonic: return "non_monotonic";
    case AnomalyKind::bracket_never_fails: return "bracket_never_fails";
    case AnomalyKind::bracket_never_holds: return "bracket_never_holds";
    case AnomalyKind::run_error: return "run_error";
    case AnomalyKind::gave_up: return "gave_up";
    case AnomalyKind::run_limit: return "run_limit";
  }
  return "unknown";
}

const char* search_status_name(SearchStatus status) {
  switch (status) {
    case SearchStatus::running: return "running";
    case SearchStatus::converged: return "converged";
    case SearchStatus::bracket_never_fails: return "bracket_never_fails";
    case SearchStatus::bracket_never_holds: return "bracket_never_holds";
    case SearchStatus::gave_up: return "gave_up";
    case SearchStatus::run_limit: return "run_limit";
  }
  return "unknown";
}

CriticalDiameterSearch::CriticalDiameterSearch(BisectionParams params) : params_(params) {
  if (auto why = bisection_params_problem(params_); !why.empty()) throw std::invalid_argument(why);
}

double on_diameter_grid(double diameter_mm) { return std::round(diameter_mm / diameter_grid_mm) * diameter_grid_mm; }

double CriticalDiameterSearch::on_grid(double d) const {
  return std::clamp(on_diameter_grid(d), params_.d_lo_mm, params_.d_hi_mm);
}

CriticalDiameterSearch::Decision CriticalDiameterSearch::decide() const {
  const BisectionParams& p = params_;
  std::optional<double> max_hold, min_fail;
  int holds = 0, fails = 0;
  for (const Evaluation& e : evaluations_) {
    if (e.outcome.error) continue;
    if (e.outcome.fails) {
      ++fails;
      min_fail = std::min(min_fail.value_or(e.diameter_mm), e.diameter_mm);
    } else {
      ++holds;
    }
  }
  // The edge's holding end: the largest hold below the smallest failure (all holds when none failed).
  for (const Evaluation& e : evaluations_) {
    if (e.outcome.error || e.outcome.fails) continue;
    if (min_fail && !(e.diameter_mm < *min_fail)) continue;
    max_hold = std::max(max_hold.value_or(e.diameter_mm), e.diameter_mm);
  }

  Decision d;
  d.no_fail_mm = max_hold;
  d.fail_mm = min_fail;
  // Galloping step after n probes in one direction: g^(2^(n-1)) (ldexp keeps large n finite-safe).
  const auto gallop = [&](int n) { return std::pow(p.probe_growth, std::ldexp(1.0, std::min(n, 60) - 1)); };

  if (!max_hold && !min_fail) {
    const double estimate = std::isnan(p.estimate_mm) ? std::sqrt(p.d_lo_mm * p.d_hi_mm) : p.estimate_mm;
    d.next_mm = on_grid(estimate);
  } else if (!min_fail) {
    if (*max_hold >= p.d_hi_mm) {
      d.status = SearchStatus::bracket_never_fails;
      d.reason = "no failure up to the bracket's upper end d_hi = " + mm(p.d_hi_mm);
      return d;
    }
    d.next_mm = on_grid(*max_hold * gallop(holds));
  } else if (!max_hold) {
    if (*min_fail <= p.d_lo_mm) {
      d.status = SearchStatus::bracket_never_holds;
      d.reason = "fails down to the bracket's lower end d_lo = " + mm(p.d_lo_mm);
      return d;
    }
    d.next_mm = on_grid(*min_fail / gallop(fails));
  } else if (*min_fail - *max_hold < p.tolerance_mm) {
    d.status = SearchStatus::converged;
    return d;
  } else {
    d.next_mm = on_grid(0.5 * (*max_hold + *min_fail));
  }

  // Still running on the evidence: errors and the run limit come next.
  const int runs = static_cast<int>(evaluations_.size());
  if (error_streak_ > p.max_retries) {
    d.status = SearchStatus::gave_up;
    std::ostringstream why;
    why << error_streak_ << " runs in error in a row near " << mm(error_base_mm_) << "; last: " << last_error_;
    d.reason = why.str();
  } else if (runs >= p.max_runs) {
    d.status = SearchStatus::run_limit;
    d.reason = "run limit reached (max_runs = " + std::to_string(p.max_runs) + ")";
  } else if (error_streak_ > 0) {
    // Retry k at the first errored diameter nudged by +1, -1, +2, -2, ... times tolerance/4,
    // taking the other sign where the nudge would leave the bracket.
    const double step = std::ceil(error_streak_ / 2.0) * 0.25 * p.tolerance_mm;
    double nudged = error_base_mm_ + (error_streak_ % 2 == 1 ? step : -step);
    if (nudged < p.d_lo_mm || nudged > p.d_hi_mm) nudged = 2.0 * error_base_mm_ - nudged;
    d.next_mm = on_grid(nudged);
  }
  return d;
}

std::optional<double> CriticalDiameterSearch::next_diameter() const {
  const Decision d = decide();
  if (d.status != SearchStatus::running) return std::nullopt;
  return d.next_mm;
}

void CriticalDiameterSearch::record(double diameter_mm, const RunOutcome& outcome) {
  evaluations_.push_back({diameter_mm, outcome});
  if (!outcome.error) {
    error_streak_ = 0;
    return;
  }
  if (error_streak_ == 0) error_base_mm_ = diameter_mm;
  ++error_streak_;
  last_error_ = outcome.error_message.empty() ? "(no message)" : outcome.error_message;
}

BisectionResult CriticalDiameterSearch::result() const {
  const Decision d = decide();
  BisectionResult r;
  r.status = d.status;
  r.no_fail_mm = d.no_fail_mm;
  r.fail_mm = d.fail_mm;
  r.reason = d.reason;
  r.evaluations = evaluations_;
  r.runs = static_cast<int>(evaluations_.size());
  if (d.status == SearchStatus::converged) r.critical_diameter_mm = 0.5 * (*d.no_fail_mm + *d.fail_mm);

  // Anomalies in the order the evidence arrived: each error, and each outcome that contradicts an
  // earlier one (a failure at or below an earlier hold, a hold at or above an earlier failure).
  // A contradiction is named once per counterpart: the later points of a bisection inside an
  // inverted region all contradict the same hold, and repeating it would bury the message.
  std::optional<double> max_hold_so_far, min_fail_so_far;
  std::vector<double> reported;  // diameters already named in a non-monotonic anomaly
  const auto report_inversion = [&](double x, double counterpart, const std::string& message) {
    if (std::find(reported.begin(), reported.end(), counterpart) != reported.end()) return;
    r.anomalies.push_back({AnomalyKind::non_monotonic, x, message});
    reported.push_back(x);
    reported.push_back(counterpart);
  };
  for (const Evaluation& e : evaluations_) {
    const double x = e.diameter_mm;
    if (e.outcome.error) {
      ++r.error_runs;
      r.anomalies.push_back({AnomalyKind::run_error, x, "run at " + mm(x) + " in error: " + e.outcome.error_message});
      continue;
    }
    if (e.outcome.fails) {
      if (max_hold_so_far && x <= *max_hold_so_far)
        report_inversion(x, *max_hold_so_far, "fails at " + mm(x) + ", but " + mm(*max_hold_so_far) + " held");
      min_fail_so_far = std::min(min_fail_so_far.value_or(x), x);
    } else {
      if (min_fail_so_far && x >= *min_fail_so_far)
        report_inversion(x, *min_fail_so_far, "holds at " + mm(x) + ", but " + mm(*min_fail_so_far) + " failed");
      max_hold_so_far = std::max(max_hold_so_far.value_or(x), x);
    }
  }
  switch (d.status) {
    case SearchStatus::bracket_never_fails:
      r.anomalies.push_back({AnomalyKind::bracket_never_fails, params_.d_hi_mm, d.reason});
      break;
    case SearchStatus::bracket_never_holds:
      r.anomalies.push_back({AnomalyKind::bracket_never_holds, params_.d_lo_mm, d.reason});
      break;
    case SearchStatus::gave_up: r.anomalies.push_back({AnomalyKind::gave_up, error_base_mm_, d.reason}); break;
    case SearchStatus::run_limit:
      r.anomalies.push_back({AnomalyKind::run_limit, evaluations_.back().diameter_mm, d.reason});
      break;
    case SearchStatus::running:
    case SearchStatus::converged: break;
  }
  return r;
}

BisectionResult run_bisection(const BisectionParams& params, const OutcomeFunction& outcome) {
  CriticalDiameterSearch search(params);
  while (const std::optional<double> d = search.next_diameter()) {
    RunOutcome o;
    try {
      o = outcome(*d);
    } catch (const std::exception& e) {
      o = RunOutcome::errored(e.what());
    }
    search.record(*d, o);
  }
  return search.result();
}

}  // namespace hvi
