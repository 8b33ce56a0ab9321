#pragma once
// Phase 3 of a cycle (LULESH's CalcAccelerationForNodes ... CalcPositionForNodes): accelerations
// from the accumulated forces, constraints, velocities to n+1/2, positions to n+1, for nodes and
// particles alike; the kinetic energy, momentum and force work they carry go to the tallies, and
// the force accumulators are cleared for the next cycle.
#include "state.hpp"

namespace hvi {

void advance_nodes(State& s, double dt);
// The particles' forces other than contact (the SPH pair forces, per radian: sph_coupling.hpp),
// added to the contact forces in the kick; their work is not contact work (it is the SPH
// particles' internal energy change), so the ledger leaves it out of contact_work.
struct ParticleBodyForces {
  const double* fr = nullptr;
  const double* fz = nullptr;
  // Per particle, the smallest radius its ring can have (SPH: sph_axis_radius); a ring that
  // comes closer to the axis is reflected there. Null: the axis itself (r = 0).
  const double* axis_radius = nullptr;
};
void advance_particles(State& s, double dt, ParticleBodyForces body = {});

}  // namespace hvi
