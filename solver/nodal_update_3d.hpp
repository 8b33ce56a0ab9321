#pragma once
// Phase 2 of a 3D cycle (nodal_update.hpp in 3D): leapfrog of the nodes under their forces, the
// constraints (symmetry planes, walls) held, the kinetic energy, momentum, hourglass and contact
// work of the step tallied. The central difference with a varying step: the kick from v^{n-1/2}
// to v^{n+1/2} spans the mean of the two steps, dt_kick = (dt_{n-1/2} + dt_{n+1/2}) / 2, the drift
// the new step (Belytschko, Liu & Moran, Nonlinear Finite Elements, §6.2.1). With the new step
// for both, a short last step to the end time left v^{n+1/2} half a full step behind the
// internal energy: a 3D elastic impact ended 0.65% short in its ledger, 0.09% one step earlier.
#include "state_3d.hpp"

namespace hvi {

void advance_nodes_3d(State3& s, double dt_kick, double dt);

// The particles the same way, under their contact forces. On a symmetry plane (x = 0 when
// mirror_x, y = 0 when mirror_y) a sphere whose centre crosses turns as its mirror image does:
// the position and the normal velocity reflected. Their kinetic energy and momentum join the
// nodes' tallies, the work of their contact forces the contact work.
void advance_particles_3d(State3& s, double dt_kick, double dt, bool mirror_x, bool mirror_y);

}  // namespace hvi
