#pragma once
// Outcome classification of shield runs (SPEC §5) and the termination it allows: a run stops
// once perforation is seen, or once the wall has settled, and says why.
#include <optional>
#include <string>
#include <vector>

#include "run_result.hpp"
#include "scene.hpp"
#include "state.hpp"
#include "state_3d.hpp"

namespace hvi {

// Live elements of `part` connected through shared nodes to its outer edge (r >= 0.999 radius):
// "the plate", as opposed to fragments that came loose. One flag per element.
std::vector<char> plate_body(const Scene& scene, const State& s, int part);
// The same in 3D, r = sqrt(x^2 + y^2) about the impact axis (issue 15).
std::vector<char> plate_body(const Scene& scene, const State3& s, int part);

class OutcomeMonitor {
 public:
  OutcomeMonitor(const Scene& scene, const State& s);
  // The same classification of a 3D run (issue 15): r is the distance from the z axis through the
  // first contact point, masses are the model's times full_body_factor (4 for a quarter model, 2
  // for a half model).
  OutcomeMonitor(const Scene& scene, const State3& s, double full_body_factor);

  // Looks at the state now; returns a stop reason once the outcome is decided (perforation,
  // wall_settled), or nullopt.
  std::optional<StopReason> check(const State& s);
  std::optional<StopReason> check(const State3& s, double t_impact);

  // The outcome for a run that ended ok, with its evidence.
  Outcome outcome() const;
  std::optional<OutcomeEvidence> evidence() const;

 private:
  template <class View>
  std::optional<StopReason> check_view(const View& v, double since_impact, double t);

  const Scene& scene_;
  double full_ = 0;  // 3D: the model's share of the body (2D: the views' 2 pi)
  int wall_ = -1;
  double rear_z0_ = 0;  // initial rear face
  double peak_wall_ke_ = 0, peak_time_ = 0;
  // The plate body's smallest radius at the last check: 0 while it reaches the axis, otherwise an
  // opening that is not (yet) a perforation.
  double last_opening_r_ = 0;
  std::optional<OutcomeEvidence> perforation_, spall_;
};

}  // namespace hvi
