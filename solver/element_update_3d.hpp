#pragma once
// Phase 4 of a 3D cycle (element_update.hpp in 3D): for every live hexahedron, the rate of
// deformation on the half-step geometry, the shared constitutive update (material_point.hpp:
// strength, bulk viscosity, EOS, energy, temperature) to n+1, the new sound speed and the
// element's stable step, and with solver.failure the Cockcroft–Latham damage and the safeguards
// of the 2D update (folded, crushed, no sound speed, too small a step): those elements are
// listed for conversion (conversion_3d.hpp), which runs after the update and the failure check.
#include "conversion.hpp"
#include "element_update.hpp"
#include "state_3d.hpp"

namespace hvi {

ElementUpdate update_hexes(State3& s, const ElementUpdateParams& params, double dt, FailedElements& failed);

// The hexahedra's stable step in the initial state (before the CFL safety factor).
double initial_hex_time_step(const State3& s, const ViscosityParams& viscosity);

}  // namespace hvi
