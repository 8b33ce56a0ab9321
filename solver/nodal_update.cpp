#include "nodal_update.hpp"

namespace hvi {

void advance_nodes(State& s, double dt) {
  NodeStore& nodes = s.nodes;
  const int nn = nodes.size();
  double ke = 0, pz = 0, whg = 0, wc = 0;
  const bool any_dormant = s.dormant.any();
  for (int n = 0; n < nn; ++n) {
    if (!(nodes.mass[n] > 0.0)) continue;  // no live element left around it
    if (any_dormant && s.dormant.asleep(nodes.part[n])) continue;  // at rest, no force: nothing changes
    const double inv_m = 1.0 / nodes.mass[n];
    double vr = nodes.vr[n] + dt * nodes.fr[n] * inv_m;
    double vz = nodes.vz[n] + dt * nodes.fz[n] * inv_m;
    const std::uint8_t c = nodes.constraint[n];
    if (c & kFixRadial) vr = 0.0;
    if (c & kFixAxial) vz = 0.0;
    // Work of a force over the step is taken with the mean of the two half-step velocities: exactly
    // the kinetic-energy change leapfrog gives it (with v^{n+1/2} alone, a stiff penalty force
    // would show a first-order ledger error of F^2 dt^2 / 2m per step).
    const double vr_mean = 0.5 * (vr + nodes.vr[n]), vz_mean = 0.5 * (vz + nodes.vz[n]);
    nodes.vr[n] = vr;
    nodes.vz[n] = vz;
    nodes.r[n] += dt * vr;
    nodes.z[n] += dt * vz;
    ke += nodes.mass[n] * (vr * vr + vz * vz);
    pz += nodes.mass[n] * vz;
    whg -= nodes.fr_hourglass[n] * vr_mean + nodes.fz_hourglass[n] * vz_mean;
    wc -= nodes.fr_contact[n] * vr_mean + nodes.fz_contact[n] * vz_mean;
    nodes.fr[n] = nodes.fz[n] = 0.0;
    nodes.fr_hourglass[n] = nodes.fz_hourglass[n] = 0.0;
  }
  s.tally.kinetic = 0.5 * ke;
  s.tally.momentum_z = pz;
  s.tally.hourglass_work += whg * dt;
  s.tally.contact_work += wc * dt;
}

void advance_particles(State& s, double dt, ParticleBodyForces body) {
  // Particles move ballistically between contacts (leapfrog, like the nodes). A ring that reaches
  // its smallest radius, where its own section touches the axis, turns there as its mirror image:
  // r -> 2 r_axis - r, v_r -> -v_r (ParticleStore::axis_radius; an SPH ring's, from its current
  // density: ParticleBodyForces::axis_radius). A ring let through to r = 0 would be a finite mass
  // on a line: DES rings did that and stacked on the axis as a rod (docs/solver.md).
  double ke = 0, pz = 0, wc = 0;
  ParticleStore& P = s.particles;
  for (int i = 0; i < P.size(); ++i) {
    const double inv_m = 1.0 / P.mass[i];
    const double vr = P.vr[i] + dt * (body.fr ? P.fr[i] + body.fr[i] : P.fr[i]) * inv_m;
    const double vz = P.vz[i] + dt * (body.fz ? P.fz[i] + body.fz[i] : P.fz[i]) * inv_m;
    wc -= P.fr[i] * 0.5 * (vr + P.vr[i]) + P.fz[i] * 0.5 * (vz + P.vz[i]);
    P.vr[i] = vr;
    P.vz[i] = vz;
    P.r[i] += dt * vr;
    P.z[i] += dt * vz;
    const double r_axis = body.axis_radius ? body.axis_radius[i] : P.axis_radius[i];
    if (P.r[i] < r_axis) {
      P.r[i] = 2.0 * r_axis - P.r[i];
      P.vr[i] = -P.vr[i];
    }
    ke += P.mass[i] * (vr * vr + vz * vz);
    pz += P.mass[i] * vz;
    P.fr[i] = P.fz[i] = 0.0;
  }
  s.tally.kinetic += 0.5 * ke;
  s.tally.momentum_z += pz;
  s.tally.contact_work += wc * dt;
  s.tally.particle_contact_work += wc * dt;
}

}  // namespace hvi
