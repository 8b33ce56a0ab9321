#pragma once
// Phase 2 of a 3D cycle (nodal_update.hpp in 3D): leapfrog of the nodes under their forces, the
// constraints (symmetry planes, walls) held, the kinetic energy, momentum and hourglass work of
// the step tallied.
#include "state_3d.hpp"

namespace hvi {

void advance_nodes_3d(State3& s, double dt);

}  // namespace hvi
