#pragma once
// The failure transition of one velocity: from verdicts on a set of diameters (each a run that
// failed or held), the diameter at which failure is as likely as not, d50, and how wide the zone
// is where both verdicts occur. Independent of the solver, like the bisection (bisection.hpp).
//
// Why. A simulated verdict near the ballistic limit is not monotone in the diameter: the debris
// cloud's grain and the wall's last intact layers flip it from one diameter to the next (the
// Whipple shield at 7 km/s on a 0.25 mm mesh fails at 5.18, 5.7, 5.8 and 6.0 mm and holds at 5.2–5.6,
// 5.9 and 6.1–6.4 mm: docs/studies/failure_transition.md). A bisection then returns one sample of
// that zone, set by where its midpoints happened to fall, and the sample moves with the mesh more
// than the zone does. Ballistic testing meets the same scatter in experiments and defines the limit
// as the 50% point of a fitted response curve (the V50 ballistic limit of MIL-STD-662F, 1997; the
// logistic or probit response of Finney, *Probit Analysis*, 1971); this is that estimate applied to
// the model's verdicts, with the diameter in place of the velocity.
//
// Model. P(fail | d) = 1 / (1 + exp(-(a + b d))), fitted by maximum likelihood (Newton–Raphson on
// the log-likelihood, step halving when a step does not raise it). d50 = -a / b and the scale
// s = 1 / b (P goes from 10% to 90% over 2 ln 9 s = 4.39 s). The 90% interval on d50 is Wald's,
// from the inverse Fisher information by the delta method:
//   var(d50) = (var a + 2 d50 cov(a, b) + d50² var b) / b².
// Separated data (every hold below every failure) have no finite maximum: the verdict is then a
// step, d50 is the midpoint of the edge [largest hold, smallest failure], s = 0, and the interval is
// the edge. Only holds or only failures: no d50 (the scan does not reach the transition).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hvi {

struct TransitionPoint {
  double diameter_mm = 0;
  bool fails = false;
};

struct FailureTransition {
  int runs = 0;
  int failures = 0;
  std::optional<double> d50_mm;  // P(fail) = 1/2
  std::optional<double> scale_mm;  // s; 0 for a step (separated data)
  std::optional<double> d50_low_mm, d50_high_mm;  // 90% interval on d50
  std::optional<double> d10_mm, d90_mm;  // P(fail) = 0.1 and 0.9 on the fitted curve
  // Where both verdicts occur: from the smallest failing diameter to the largest holding one (only
  // when the first is below the second).
  std::optional<double> mixed_from_mm, mixed_to_mm;
  // Verdict reversals along d: neighbours (in diameter order) that go from fail to hold.
  int reversals = 0;
  bool step = false;  // separated data: one edge, no mixed zone
  std::string note;  // why there is no d50, or how it was found
};

// Diameters may repeat (a stored run and a rerun); every point counts once.
FailureTransition fit_failure_transition(std::vector<TransitionPoint> points);

// The fitted probability of failure at d (NaN without a d50).
double failure_probability(const FailureTransition& fit, double diameter_mm);

// The fit as the study and the BLE show it: every field, null where it has no value, the interval
// as "d50_interval_90_mm": [low, high].
nlohmann::json to_json(const FailureTransition& fit);

}  // namespace hvi
