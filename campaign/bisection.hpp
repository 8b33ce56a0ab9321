#pragma once
// The critical-diameter search of one velocity (SPEC §6), independent of the solver: it sees a
// diameter and whether a run at that diameter failed (perforation or spall), held, or was in error.
//
// Method. (1) Probe: evaluate the starting estimate (the empirical d_c, clamped into the bracket);
// while no failure has been seen, step up from the largest holding diameter by g, g^2, g^4, ...
// (a galloping search: the step in log d doubles each time, g = probe_growth); while no diameter
// below the smallest failure has held, step down the same way. Steps are clamped to the bracket,
// and a bracket end that has been evaluated with the same verdict ends the search: "never fails" /
// "never holds", d_c null with the reason. (2) Bisect the edge [d_no_fail, d_fail] at its midpoint
// until d_fail - d_no_fail < tolerance; d_c = the midpoint of the final edge.
//
// Cost: once the probe has confirmed an edge of width W0, bisection takes
// floor(log2(W0 / tolerance)) + 1 runs (W0 >= tolerance; midpoints are rounded to the 1e-4 mm grid).
// The probe takes at most 1 + ceil(log2(ln D / ln g + 1)) runs for an estimate off by a factor D
// (n steps reach g^(2^n - 1)): 2 runs when D <= g, fewer when a step is clamped to the bracket end.
//
// State machine. Every decision is a function of the recorded evaluations (and the error streak),
// so the campaign can drive several velocities in parallel (`next_diameter()` / `record()`), and
// resume: replaying stored results in the order they were recorded reproduces every request
// bit-for-bit, so each request is found in the store and nothing is run again. Diameters are
// rounded to a 1e-4 mm grid so that stored inputs compare equal.
//
// Non-monotonic outcomes (a failure below a holding diameter among the evaluated points) are
// reported, never hidden. Note that the search's own requests never contradict each other (each
// lies inside the current edge or beyond the evidence, error retries included), so an inversion
// shows only through points recorded for other reasons: stored runs of an earlier search of the
// same shield and velocity, a repeated diameter whose run gives another verdict. When the evidence
// is inverted the search refines the lowest edge (largest hold below the smallest failure): the
// conservative d_c. Each inversion is named once per counterpart point.
//
// Errors (SPEC §5: never counted as an outcome). Rule: a run in error is reported as an anomaly
// and retried at the diameter nudged by +tolerance/4, then by -tolerance/4 (the other sign where
// the nudge would leave the bracket); after max_retries consecutive failed retries (default 2:
// three runs in error in a row) the search stops with d_c null and the last error as the reason.
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hvi {

struct BisectionParams {
  double d_lo_mm = 0.5;  // bracket (SPEC §3: projectile diameters 0.5–10 mm)
  double d_hi_mm = 10.0;
  double tolerance_mm = 0.05;  // stop when d_fail - d_no_fail < tolerance
  double estimate_mm = std::numeric_limits<double>::quiet_NaN();  // empirical d_c; NaN: sqrt(lo hi)
  double probe_growth = 1.25;  // g, first probe step as a ratio (> 1)
  int max_retries = 2;  // retries of a run in error before the search stops
  int max_runs = 64;  // safety stop (a [0.5, 10] mm bracket at 1e-3 mm needs ~20)
};

// Empty when the parameters are usable, else one line naming the field (for the caller's error).
std::string bisection_params_problem(const BisectionParams& params);

// The verdict of one run: fails (perforation or spall) or holds, or error (not an outcome).
struct RunOutcome {
  bool fails = false;
  bool error = false;
  std::string error_message;

  static RunOutcome failed() { return {true, false, {}}; }
  static RunOutcome held() { return {false, false, {}}; }
  static RunOutcome errored(std::string why) { return {false, true, std::move(why)}; }
};

struct Evaluation {
  double diameter_mm = 0.0;
  RunOutcome outcome;
};

enum class AnomalyKind { non_monotonic, bracket_never_fails, bracket_never_holds, run_error, gave_up, run_limit };
const char* anomaly_name(AnomalyKind kind);

struct Anomaly {
  AnomalyKind kind;
  double diameter_mm;  // the evaluation it concerns (the bracket end for never_fails/never_holds)
  std::string message;
};

enum class SearchStatus { running, converged, bracket_never_fails, bracket_never_holds, gave_up, run_limit };
const char* search_status_name(SearchStatus status);

struct BisectionResult {
  SearchStatus status = SearchStatus::running;
  std::optional<double> critical_diameter_mm;  // midpoint of the final edge; null unless converged
  std::optional<double> no_fail_mm;  // the edge's holding end, when one is known
  std::optional<double> fail_mm;  // the edge's failing end, when one is known
  std::string reason;  // why there is no d_c (empty when converged)
  std::vector<Evaluation> evaluations;  // in the order recorded
  int runs = 0;  // evaluations, errors included (each cost a run)
  int error_runs = 0;
  std::vector<Anomaly> anomalies;
};

class CriticalDiameterSearch {
 public:
  explicit CriticalDiameterSearch(BisectionParams params);  // throws std::invalid_argument

  // The diameter to run next; nullopt once the search has ended (see result().status). Calling it
  // again without recording returns the same diameter.
  std::optional<double> next_diameter() const;
  // Any diameter may be recorded, requested or not (stored runs, late parallel results).
  void record(double diameter_mm, const RunOutcome& outcome);

  bool done() const { return !next_diameter().has_value(); }
  BisectionResult result() const;
  const BisectionParams& params() const { return params_; }
  const std::vector<Evaluation>& evaluations() const { return evaluations_; }

 private:
  struct Decision {
    SearchStatus status = SearchStatus::running;
    double next_mm = 0.0;  // when running
    std::optional<double> no_fail_mm, fail_mm;
    std::string reason;
  };
  Decision decide() const;
  double on_grid(double diameter_mm) const;

  BisectionParams params_;
  std::vector<Evaluation> evaluations_;
  int error_streak_ = 0;  // consecutive runs in error
  double error_base_mm_ = 0.0;  // the diameter whose run first errored in the streak
  std::string last_error_;
};

// A diameter on the 1e-4 mm grid every campaign diameter lies on (so that the same diameter asked
// for twice, by the search or by the transition scan, is the same scene and finds the same run).
double on_diameter_grid(double diameter_mm);

// Drives a search to its end with a synchronous callback. A callback that throws counts as a run in
// error with the exception's message.
using OutcomeFunction = std::function<RunOutcome(double diameter_mm)>;
BisectionResult run_bisection(const BisectionParams& params, const OutcomeFunction& outcome);

}  // namespace hvi
