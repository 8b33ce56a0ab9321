#pragma once
// The incremental penalty spring of every contact (solid contact in 2D and 3D, particle contact in
// 3D): F = max(0, F_prev + k d(delta)), with a dashpot while touching,
// F_total = max(0, F + 2 zeta sqrt(k m*) v_closing). Work done on the spring is then exactly what
// it gives back however k changes with the step, and a contact that starts already overlapping
// (a face exposed by conversion, a particle born squeezed) stores nothing: at its first step the
// increment is the pair's own closing motion over the step, min(delta, max(0, v_closing) dt)
// (NUMERICS.md: ramp new contacts in).
#include <algorithm>
#include <cmath>

namespace hvi {

struct SpringState {
  double force = 0;  // the spring's (undamped) force
  double penetration = 0;  // its overlap when it had that force
};

// previous: the spring of the same contact last step, or nullptr for a new one; now receives
// this step's. Returns the normal force, dashpot included (>= 0).
inline double incremental_spring_force(const SpringState* previous, SpringState& now, double penetration,
                                       double closing, double k, double m_reduced, double damping_ratio, double dt) {
  const double increment =
      previous ? penetration - previous->penetration : std::min(penetration, std::max(0.0, closing) * dt);
  now.force = std::max(0.0, (previous ? previous->force : 0.0) + k * increment);
  now.penetration = penetration;
  return std::max(0.0, now.force + 2.0 * damping_ratio * std::sqrt(k * m_reduced) * closing);
}

}  // namespace hvi
