#include "conversion_3d.hpp"

#include <cmath>

namespace hvi {

void convert_failed_hexes(State3& s, FailedElements& failed, PenaltyContact3& contact) {
  if (failed.empty()) return;
  NodeStore3& nodes = s.nodes;
  HexElementStore& elems = s.elems;
  ParticleStore3& P = s.particles;
  for (const FailedElements::Entry& entry : failed.entries()) {
    const int e = entry.element;
    if (!elems.alive[e]) continue;
    const auto& nd = elems.nodes[e];
    const double m = elems.mass[e], share = 0.125 * m;
    double v[3] = {0, 0, 0}, c[3] = {0, 0, 0}, ke_shares = 0;
    for (int n : nd) {
      const double u[3] = {nodes.vx[n], nodes.vy[n], nodes.vz[n]};
      const double x[3] = {nodes.x[n], nodes.y[n], nodes.z[n]};
      for (int k = 0; k < 3; ++k) {
        v[k] += 0.125 * u[k];
        c[k] += 0.125 * x[k];
      }
      ke_shares += 0.5 * share * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    }
    const double ke_particle = 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    s.tally.eroded += ke_shares - ke_particle;
    s.tally.kinetic += ke_particle - ke_shares;
    s.tally.internal_end_of_step -= elems.energy[e];
    s.tally.internal -= elems.energy[e];
    s.tally.particle_energy += elems.energy[e];
    P.x.push_back(c[0]);
    P.y.push_back(c[1]);
    P.z.push_back(c[2]);
    P.vx.push_back(v[0]);
    P.vy.push_back(v[1]);
    P.vz.push_back(v[2]);
    P.fx.push_back(0.0);
    P.fy.push_back(0.0);
    P.fz.push_back(0.0);
    P.mass.push_back(m);
    // a folded element's current volume may be meaningless: the reference one then
    const double volume = elems.volume[e] > 0.0 ? elems.volume[e] : elems.volume0[e];
    P.radius.push_back(0.5 * std::cbrt(volume));
    P.energy.push_back(elems.energy[e]);
    P.temperature.push_back(elems.temperature[e]);
    P.part.push_back(elems.part[e]);
    P.element.push_back(e);
    P.mode.push_back(entry.mode);
    elems.alive[e] = 0;
    s.parts[elems.part[e]].converted_mass[static_cast<int>(entry.mode)] += m;
    ++s.converted.elements;
    if (entry.mode == FailureMode::none) ++s.converted.by_distortion;
    switch (entry.cause) {
      case ConversionCause::folded: ++s.converted.folded; break;
      case ConversionCause::crushed: ++s.converted.crushed; break;
      case ConversionCause::small_step: ++s.converted.small_step; break;
      case ConversionCause::no_sound_speed: ++s.converted.no_sound_speed; break;
      case ConversionCause::failure_criterion:
      case ConversionCause::requested: break;
    }
    for (int n : nd) {
      nodes.mass[n] -= share;
      if (--s.node_live_elems[n] == 0) {  // a node with no element left carries nothing
        nodes.mass[n] = 0.0;
        nodes.vx[n] = nodes.vy[n] = nodes.vz[n] = 0.0;
      }
    }
  }
  failed.clear();
  contact.rebuild_surfaces(nodes, elems);
}

}  // namespace hvi
