#include "nodal_update_3d.hpp"

namespace hvi {

void advance_nodes_3d(State3& s, double dt_kick, double dt) {
  NodeStore3& nodes = s.nodes;
  const int nn = nodes.size();
  double ke = 0, px = 0, py = 0, pz = 0, whg = 0, wc = 0;
  const bool any_dormant = s.dormant.any();
  for (int n = 0; n < nn; ++n) {
    if (!(nodes.mass[n] > 0.0)) continue;
    if (any_dormant && s.dormant.asleep(nodes.part[n])) continue;  // at rest, no force: nothing changes
    const double inv_m = 1.0 / nodes.mass[n];
    double vx = nodes.vx[n] + dt_kick * nodes.fx[n] * inv_m;
    double vy = nodes.vy[n] + dt_kick * nodes.fy[n] * inv_m;
    double vz = nodes.vz[n] + dt_kick * nodes.fz[n] * inv_m;
    const std::uint8_t c = nodes.constraint[n];
    if (c & kFixX) vx = 0.0;
    if (c & kFixY) vy = 0.0;
    if (c & kFixZ) vz = 0.0;
    // The work of the hourglass and contact forces with the mean of the two half-step velocities,
    // as in 2D (exactly the kinetic-energy change leapfrog gives them).
    const double ux = 0.5 * (vx + nodes.vx[n]), uy = 0.5 * (vy + nodes.vy[n]), uz = 0.5 * (vz + nodes.vz[n]);
    whg -= nodes.fx_hourglass[n] * ux + nodes.fy_hourglass[n] * uy + nodes.fz_hourglass[n] * uz;
    wc -= nodes.fx_contact[n] * ux + nodes.fy_contact[n] * uy + nodes.fz_contact[n] * uz;
    nodes.vx[n] = vx;
    nodes.vy[n] = vy;
    nodes.vz[n] = vz;
    nodes.x[n] += dt * vx;
    nodes.y[n] += dt * vy;
    nodes.z[n] += dt * vz;
    ke += nodes.mass[n] * (vx * vx + vy * vy + vz * vz);
    px += nodes.mass[n] * vx;
    py += nodes.mass[n] * vy;
    pz += nodes.mass[n] * vz;
    nodes.fx[n] = nodes.fy[n] = nodes.fz[n] = 0.0;
    nodes.fx_hourglass[n] = nodes.fy_hourglass[n] = nodes.fz_hourglass[n] = 0.0;
  }
  s.tally.kinetic = 0.5 * ke;
  s.tally.momentum = {px, py, pz};
  // a force's work is what it gave the kinetic energy: over the kick
  s.tally.hourglass_work += whg * dt_kick;
  s.tally.contact_work += wc * dt_kick;
}

void advance_particles_3d(State3& s, double dt_kick, double dt, bool mirror_x, bool mirror_y) {
  ParticleStore3& P = s.particles;
  double ke = 0, px = 0, py = 0, pz = 0, wc = 0;
  for (int i = 0; i < P.size(); ++i) {
    const double inv_m = 1.0 / P.mass[i];
    const double vx = P.vx[i] + dt_kick * P.fx[i] * inv_m, vy = P.vy[i] + dt_kick * P.fy[i] * inv_m,
                 vz = P.vz[i] + dt_kick * P.fz[i] * inv_m;
    wc -= P.fx[i] * 0.5 * (vx + P.vx[i]) + P.fy[i] * 0.5 * (vy + P.vy[i]) + P.fz[i] * 0.5 * (vz + P.vz[i]);
    P.vx[i] = vx;
    P.vy[i] = vy;
    P.vz[i] = vz;
    P.x[i] += dt * vx;
    P.y[i] += dt * vy;
    P.z[i] += dt * vz;
    if (mirror_x && P.x[i] < 0.0) {
      P.x[i] = -P.x[i];
      P.vx[i] = -P.vx[i];
    }
    if (mirror_y && P.y[i] < 0.0) {
      P.y[i] = -P.y[i];
      P.vy[i] = -P.vy[i];
    }
    ke += P.mass[i] * (vx * vx + vy * vy + vz * vz);
    px += P.mass[i] * P.vx[i];
    py += P.mass[i] * P.vy[i];
    pz += P.mass[i] * vz;
    P.fx[i] = P.fy[i] = P.fz[i] = 0.0;
  }
  s.tally.kinetic += 0.5 * ke;
  s.tally.momentum[0] += px;
  s.tally.momentum[1] += py;
  s.tally.momentum[2] += pz;
  s.tally.contact_work += wc * dt_kick;
}

}  // namespace hvi
