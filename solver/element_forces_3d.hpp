#pragma once
// Phase 1 of a 3D cycle (element_forces.hpp in 3D): each live hexahedron's internal forces at x^n
// from its one-point stress, f_iI = -sigma_ij b_jI, and Flanagan–Belytschko viscous hourglass
// control, added to the nodes' accumulators (the hourglass share also to f*_hourglass).
#include "element_forces.hpp"
#include "state_3d.hpp"

namespace hvi {

void calc_forces_for_hexes(State3& s, const HourglassParams& hourglass);

}  // namespace hvi
