#pragma once
// The transition scan of a campaign velocity (the campaign's "transition_scan"; issue 12): once the
// bisection has found d_c, a grid of diameters around it is run, and the BLE fits the failure
// transition (failure_transition.hpp) to every verdict at that velocity — the search's and the
// grid's — to give d50, its 90% interval and the zone where both verdicts occur beside d_c.
//
// Why. Near the limit the model's verdict is not monotone in the diameter (the Whipple shield at
// 7 km/s on the 0.25 mm mesh fails at 5.18, 5.7, 5.8 and 6.0 mm and holds between;
// docs/studies/failure_transition.md), so a bisection's d_c is one sample of a zone whose width its
// bracket does not show. The scan measures the zone on every velocity of the curve, at a cost
// stated in advance: `points` runs per velocity at most (fewer where a grid point is a stored run).
//
// Grid. d_i = d_c (1 + w (2 i / (n - 1) - 1)), i = 0 .. n - 1, w = half_width_pct / 100: n points
// evenly spaced over d_c ± w d_c, each on the campaign's 1e-4 mm diameter grid (bisection.hpp) and
// clamped into the diameter bracket; duplicates (after rounding or clamping) count once. The grid
// depends only on d_c, so a resumed campaign asks for the same diameters and finds them stored.
//
// Fit. Every run at the velocity on the campaign's mesh counts once (one diameter is one scene,
// hence one run): the bisection's steps and the grid's. Fitting the search's points with the
// grid's is sound although the search chose them from earlier verdicts: for a sequential design
// the likelihood is the same product over the observed points (the design is ignorable; Berger &
// Wolpert, *The Likelihood Principle*, 1988), which is how the up-and-down methods of ballistic
// testing are fitted too (Dixon & Mood 1948).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hvi {

struct TransitionScanParams {
  int points = 9;  // grid diameters per velocity, >= 3
  double half_width_pct = 20;  // the grid spans d_c (1 ± half_width_pct / 100)
};

// The grid of one velocity, ascending, unique, inside [d_lo_mm, d_hi_mm].
std::vector<double> transition_scan_diameters(const TransitionScanParams& params, double d_c_mm, double d_lo_mm,
                                              double d_hi_mm);

// The document's "transition_scan": absent or false (no scan), true (the defaults above), or an
// object {"points": n, "half_width_pct": w}. Throws ConfigError naming the field.
std::optional<TransitionScanParams> transition_scan_from_json(const nlohmann::json* value);
nlohmann::json to_json(const TransitionScanParams& params);

}  // namespace hvi
