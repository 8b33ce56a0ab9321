#include "initial_state.hpp"

#include <algorithm>
#include <stdexcept>

#include "axisymmetric_quad.hpp"
#include "mesher.hpp"
#include "sound_speed.hpp"

namespace hvi {

State initial_state(const Scene& scene, const std::vector<PartModel>& models) {
  State s;
  const Mesh mesh = build_mesh(scene);
  const int nn = mesh.num_nodes(), ne = mesh.num_elems();
  NodeStore& nodes = s.nodes;
  ElementStore& elems = s.elems;
  nodes.resize(nn);
  elems.resize(ne);
  for (int n = 0; n < nn; ++n) {
    nodes.r[n] = mesh.r[n];
    nodes.z[n] = mesh.z[n];
    nodes.part[n] = mesh.node_part[n];
    const PartSpec& part = scene.parts[mesh.node_part[n]];
    nodes.vr[n] = part.velocity_r;
    nodes.vz[n] = part.velocity_z;
  }
  // Constraints: the symmetry axis, laterally confined parts, held plate edges (SPEC §1).
  std::vector<double> part_r_max(scene.parts.size(), 0.0);
  for (int n = 0; n < nn; ++n) part_r_max[nodes.part[n]] = std::max(part_r_max[nodes.part[n]], nodes.r[n]);
  for (int n = 0; n < nn; ++n) {
    const PartSpec& part = scene.parts[nodes.part[n]];
    std::uint8_t c = kFreeNode;
    if (nodes.r[n] == 0.0 || part.confine_radial) c |= kFixRadial;
    if (part.fix_outer_edge && part.shape == Shape::plate) {
      const double tol = 1e-9 * std::max(part.radius, part.thickness);
      if (nodes.r[n] >= part_r_max[nodes.part[n]] - tol && nodes.z[n] >= part.front_z - tol) c |= kFixAxial;
    }
    nodes.constraint[n] = c;
    if (c & kFixRadial) nodes.vr[n] = 0;
    if (c & kFixAxial) nodes.vz[n] = 0;
  }
  for (int e = 0; e < ne; ++e) {
    elems.nodes[e] = mesh.quads[e];
    elems.part[e] = mesh.elem_part[e];
    const PartModel& m = models[elems.part[e]];
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = nodes.r[mesh.quads[e][i]];
      z[i] = nodes.z[mesh.quads[e][i]];
    }
    const QuadGeometry g = quad_geometry(r, z);
    if (!(g.area > 0.0)) throw std::runtime_error("mesher produced an element with non-positive area");
    elems.volume0[e] = elems.volume[e] = g.volume;
    elems.mass[e] = m.density0 * g.volume;
    elems.temperature[e] = scene.parts[elems.part[e]].material.room_temperature;
    // Lumped mass consistent with the one-point force integration: each node carries a quarter
    // of the element's ring mass, so a uniform stress gives a uniform acceleration. (The row-sum
    // of the consistent mass, rho Int N_I r dA, does not match one-point forces near the axis:
    // a uniaxial-strain column then grows spurious shear and hourglass motion.)
    for (int i = 0; i < 4; ++i) nodes.mass[mesh.quads[e][i]] += 0.25 * elems.mass[e];
    elems.sound_speed[e] = reference_sound_speed(m);
  }
  s.node_live_elems.assign(nn, 0);
  for (int e = 0; e < ne; ++e)
    for (int n : elems.nodes[e]) s.node_live_elems[n]++;
  s.parts.assign(scene.parts.size(), PartRecord{});
  const SolverSpec& sp = scene.solver;
  s.solid_contact =
      std::make_unique<PenaltyContact>(nodes, elems, static_cast<int>(scene.parts.size()), sp.contact_penalty,
                                       sp.contact_damping, sp.contact_closing_fraction, sp.contact_carry_angle_deg);
  ParticleContactParams pc;
  pc.penalty_scale = sp.particle_penalty;
  pc.friction = sp.friction;
  pc.damping_ratio = sp.particle_damping;
  pc.closing_fraction = sp.contact_closing_fraction;
  pc.particle_pairs = sp.particle_kind == ParticleKind::des;
  pc.mass_weighted_face_load = sp.face_load_split == FaceLoadSplit::mass;
  s.particle_contact = std::make_unique<ParticleContact>(pc);
  return s;
}

}  // namespace hvi
