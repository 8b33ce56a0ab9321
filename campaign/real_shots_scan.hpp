#pragma once
// Real shots scored by the model's probability of failure (hvi validate whipple --transition-scan):
// each shot is run at a grid of diameters around its own, with everything else the shot's, and the
// failure transition fitted to those verdicts (failure_transition.hpp) gives P(fail) at the shot's
// diameter.
//
// Why. Near the ballistic limit the model's verdict is not monotone in the diameter
// (docs/studies/failure_transition.md): one run of a shot that lies in the model's mixed zone is a
// sample of a coin that may be weighted either way, and scoring it right or wrong says little about
// the model. P(fail) from the shot's neighbourhood is what the model predicts for that shot; it is
// scored right when it is on the experiment's side of 1/2, and by the Brier score
// mean (P - y)^2 (Brier 1950; y = 1 for a perforated wall), which the equation's 0/1 verdict gets as
// its error rate. The grid is the campaigns' (transition_scan.hpp): n diameters over d (1 ± w), the
// middle one the shot's own diameter, so the shot's single run is one of them. Separated verdicts
// (every hold below every failure) make the fit a step, and P is then 0 or 1: the grid saw no
// scatter, and the Brier score takes the call at its word.
#include <optional>
#include <vector>

#include "failure_transition.hpp"
#include "real_shots.hpp"
#include "real_shots_validation.hpp"
#include "transition_scan.hpp"

namespace hvi {

// The shot at every grid diameter (ascending), its own diameter exactly where the grid meets it.
std::vector<RealShot> real_shot_scan_variants(const RealShot& shot, const TransitionScanParams& params);

struct RealShotScan {
  RealShot shot;
  std::vector<RealShotResult> runs;  // one per grid diameter, ascending
  FailureTransition fit;  // over the runs with an outcome
  // P(fail | d_shot): the fit's, or 0 / 1 when every run held / failed; null when no run has an
  // outcome or the verdicts fall with the diameter (no d50).
  std::optional<double> p_fail;
};

// Groups `results` (run_real_shots of the variants of `shots`, in order) per shot and fits each.
std::vector<RealShotScan> score_real_shot_scans(const std::vector<RealShot>& shots,
                                                const std::vector<RealShotResult>& results,
                                                const TransitionScanParams& params);

}  // namespace hvi
