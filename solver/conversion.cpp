#include "conversion.hpp"

#include <algorithm>
#include <cmath>

#include "axisymmetric_quad.hpp"
#include "sph_axisymmetric.hpp"

namespace hvi {

namespace {

// Where the particles of a converted element go (SPEC §1: one particle, "more if a scene asks"):
// the quad mapped bilinearly from [-1, 1]^2 (element nodes at (-1,-1), (1,-1), (1,1), (-1,1)) and
// cut into n x n equal parametric cells. Each cell gives its centroid (r = Int r dA / A), its area
// and its share of the element's volume Int r dA, which is its share of the mass (the one-point
// element's density is uniform). A folded or non-convex quad, one with a node across the axis
// (r < 0: its sub-cells there have a negative ring volume, and would be particles of negative
// mass; seen on a 3 x 3 Whipple wall at 8.75 mm, whose run then failed), or n = 1, gives the one cell.
struct SubCell {
  double r, z, area, volume_fraction;
};

std::vector<SubCell> sub_cells(const double r[4], const double z[4], int n, double fallback_area) {
  const QuadGeometry g = quad_geometry(r, z);
  const bool positive = g.area > 0 && g.volume > 0;
  const bool across_axis = std::min({r[0], r[1], r[2], r[3]}) < 0.0;
  if (n <= 1 || !positive || across_axis || !quad_is_convex(r, z)) {
    const double rc = positive ? g.volume / g.area : 0.25 * (r[0] + r[1] + r[2] + r[3]);
    return {{rc, 0.25 * (z[0] + z[1] + z[2] + z[3]), g.area > 0 ? g.area : fallback_area, 1.0}};
  }
  auto map = [&](double xi, double eta, double& rr, double& zz) {
    const double N[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                         0.25 * (1 - xi) * (1 + eta)};
    rr = zz = 0;
    for (int i = 0; i < 4; ++i) {
      rr += N[i] * r[i];
      zz += N[i] * z[i];
    }
  };
  std::vector<SubCell> cells;
  double total = 0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      const double xi0 = -1 + 2.0 * a / n, xi1 = -1 + 2.0 * (a + 1) / n;
      const double eta0 = -1 + 2.0 * b / n, eta1 = -1 + 2.0 * (b + 1) / n;
      double sr[4], sz[4];
      map(xi0, eta0, sr[0], sz[0]);
      map(xi1, eta0, sr[1], sz[1]);
      map(xi1, eta1, sr[2], sz[2]);
      map(xi0, eta1, sr[3], sz[3]);
      const QuadGeometry sc = quad_geometry(sr, sz);
      cells.push_back({sc.volume / sc.area, 0.25 * (sz[0] + sz[1] + sz[2] + sz[3]), sc.area, sc.volume});
      total += sc.volume;
    }
  for (SubCell& c : cells) c.volume_fraction /= total;
  return cells;
}

void count(ConversionCounts& counts, const FailedElements::Entry& entry) {
  ++counts.elements;
  if (entry.mode == FailureMode::none) ++counts.by_distortion;
  switch (entry.cause) {
    case ConversionCause::folded: ++counts.folded; break;
    case ConversionCause::crushed: ++counts.crushed; break;
    case ConversionCause::small_step: ++counts.small_step; break;
    case ConversionCause::no_sound_speed: ++counts.no_sound_speed; break;
    case ConversionCause::failure_criterion:
    case ConversionCause::requested: break;
  }
}

// An SPH particle continues its element's material point (issue 13): the density m / V of the
// one-point element (uniform, so every sub-cell has it), its stress, plastic strain, damage,
// temperature and sound speed, and its share of the internal energy. A failure criterion makes it
// fractured; a safeguard (or nothing: a folded element did not fail) leaves it intact, with its
// part's own models (sph_materials.hpp). A caller's request (convert_elements: tests that start
// from debris) makes debris, fractured. Positions, velocities and masses stay in the
// ParticleStore (the caller pushes them); the SPH store holds copies its loops refresh.
void push_sph_state(SphParticleStore& sph, const ElementStore& elems, const FailedElements::Entry& entry,
                    double volume_fraction) {
  const int e = entry.element;
  sph.r.push_back(0.0);
  sph.z.push_back(0.0);
  sph.vr.push_back(0.0);
  sph.vz.push_back(0.0);
  sph.mass.push_back(elems.mass[e] * volume_fraction);
  sph.density.push_back(elems.mass[e] / elems.volume[e]);
  sph.h.push_back(0.0);  // from the area m / (rho r): initialise_sph
  sph.section_radius.push_back(0.0);  // its radius at conversion: SphCoupling::add_sph_particles
  sph.pressure.push_back(elems.pressure[e]);
  sph.s_rr.push_back(elems.s_rr[e]);
  sph.s_zz.push_back(elems.s_zz[e]);
  sph.s_tt.push_back(elems.s_tt[e]);
  sph.s_rz.push_back(elems.s_rz[e]);
  sph.plastic_strain.push_back(elems.plastic_strain[e]);
  sph.temperature.push_back(elems.temperature[e]);
  sph.damage.push_back(entry.damage);
  sph.energy.push_back(elems.energy[e] * volume_fraction);
  sph.sound_speed.push_back(elems.sound_speed[e]);
  sph.viscosity_factor.push_back(1.0);  // full viscosity until its own first step (SphParams::shear_limiter)
  sph.part.push_back(elems.part[e]);
  const bool fractured = entry.cause == ConversionCause::failure_criterion || entry.cause == ConversionCause::requested;
  sph.fractured.push_back(fractured ? 1 : 0);
}

}  // namespace

ConversionParams ConversionParams::from(const SolverSpec& solver) {
  ConversionParams p;
  p.split = solver.particles_per_element == 9 ? 3 : solver.particles_per_element == 4 ? 2 : 1;
  p.sph = solver.particle_kind == ParticleKind::sph;
  return p;
}

void convert_failed_elements(State& s, const ConversionParams& params, FailedElements& failed) {
  if (failed.empty()) return;
  NodeStore& nodes = s.nodes;
  ElementStore& elems = s.elems;
  ParticleStore& P = s.particles;
  EnergyTally& tally = s.tally;
  for (const FailedElements::Entry& entry : failed.entries()) {
    const int e = entry.element;
    if (!elems.alive[e]) continue;
    const auto& nd = elems.nodes[e];
    const double m = elems.mass[e];
    const double share = 0.25 * m;  // each node's share of the element's ring mass (initial_state.cpp)
    // The particle takes the element's share of each node's momentum: its velocity is the mean of
    // the four node velocities, and momentum is conserved exactly. The kinetic energy the shares
    // had beyond that of the mean velocity is booked as "eroded" (SPEC §1 energy ledger).
    double vr = 0, vz = 0, ke_shares = 0;
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) {
      const int n = nd[i];
      vr += 0.25 * nodes.vr[n];
      vz += 0.25 * nodes.vz[n];
      ke_shares += 0.5 * share * (nodes.vr[n] * nodes.vr[n] + nodes.vz[n] * nodes.vz[n]);
      r[i] = nodes.r[n];
      z[i] = nodes.z[n];
    }
    const double ke_particle = 0.5 * m * (vr * vr + vz * vz);  // every particle of it moves at (vr, vz)
    tally.eroded += ke_shares - ke_particle;
    tally.kinetic += ke_particle - ke_shares;
    tally.internal_end_of_step -= elems.energy[e];
    tally.internal -= elems.energy[e];
    tally.particle_energy += elems.energy[e];

    const double r_mean = 0.25 * (r[0] + r[1] + r[2] + r[3]);
    const double fallback_area = elems.volume0[e] / std::max(r_mean, 1e-12);  // a folded cell's size
    const std::vector<SubCell> cells = sub_cells(r, z, params.split, fallback_area);
    double element_area = 0;
    for (const SubCell& c : cells) {
      P.r.push_back(c.r);
      P.z.push_back(c.z);
      P.vr.push_back(vr);
      P.vz.push_back(vz);
      P.fr.push_back(0.0);
      P.fz.push_back(0.0);
      P.mass.push_back(m * c.volume_fraction);
      // Nominal contact radius: half the cell's equivalent size sqrt(A), the largest disc that fits
      // the cell it came from. It starts at zero ("to be fitted"): the particle contact fits it to
      // the free space around it and lets it grow back to nominal (particle_contact.hpp).
      P.nominal_radius.push_back(0.5 * std::sqrt(c.area));
      P.axis_radius.push_back(sph_axis_radius(m * c.volume_fraction, m / elems.volume[e]));
      P.contact_time_scale.push_back(1.0 / params.split);
      P.radius.push_back(0.0);
      P.energy.push_back(elems.energy[e] * c.volume_fraction);
      P.temperature.push_back(elems.temperature[e]);
      P.part.push_back(elems.part[e]);
      P.mode.push_back(entry.mode);
      P.element.push_back(e);
      if (params.sph) push_sph_state(s.sph, elems, entry, c.volume_fraction);
      element_area += c.area;
    }

    elems.alive[e] = 0;
    double rc = 0, zc = 0;
    for (const SubCell& c : cells) {
      rc += c.volume_fraction * c.r;
      zc += c.volume_fraction * c.z;
    }
    s.particle_contact->note_new_faces(rc, zc, 2.0 * std::sqrt(element_area));
    s.parts[elems.part[e]].converted_mass[static_cast<int>(entry.mode)] += m;
    count(s.converted, entry);
    for (int n : nd) {
      nodes.mass[n] -= share;
      if (--s.node_live_elems[n] == 0) {
        // A node with no element left carries nothing: its momentum went to the particles.
        nodes.mass[n] = 0.0;
        nodes.vr[n] = nodes.vz[n] = 0.0;
      }
    }
  }
  failed.clear();
  s.solid_contact->rebuild_surfaces(nodes, elems);
}

void convert_elements(State& s, const ConversionParams& params, const std::vector<int>& elements) {
  FailedElements failed;
  for (int e : elements) failed.add(e, FailureMode::none, ConversionCause::requested);
  convert_failed_elements(s, params, failed);
}

}  // namespace hvi
