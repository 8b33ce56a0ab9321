#include "simulation_3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "conversion_3d.hpp"
#include "hexahedron.hpp"
#include "nodal_update_3d.hpp"
#include "part_model.hpp"
#include "sound_speed.hpp"

namespace hvi {

namespace {

State3 initial_state_3d(const Scene3& scene, const std::vector<PartModel>& models) {
  const Mesh3& mesh = scene.mesh;
  if (scene.velocity.size() != scene.parts.size())
    throw std::invalid_argument("3D scene: one initial velocity per part");
  State3 s;
  NodeStore3& nodes = s.nodes;
  HexElementStore& elems = s.elems;
  const int nn = mesh.num_nodes(), ne = mesh.num_elems();
  nodes.resize(nn);
  elems.resize(ne);
  double extent = 0;
  for (int n = 0; n < nn; ++n)
    extent = std::max({extent, std::abs(mesh.x[n]), std::abs(mesh.y[n]), std::abs(mesh.z[n])});
  for (int n = 0; n < nn; ++n) {
    nodes.x[n] = mesh.x[n];
    nodes.y[n] = mesh.y[n];
    nodes.z[n] = mesh.z[n];
    nodes.part[n] = mesh.node_part[n];
    const auto& v = scene.velocity[mesh.node_part[n]];
    nodes.vx[n] = v[0];
    nodes.vy[n] = v[1];
    nodes.vz[n] = v[2];
    const double pos[3] = {mesh.x[n], mesh.y[n], mesh.z[n]};
    for (const PlaneConstraint& c : scene.constraints)
      if (std::abs(pos[c.axis] - c.value) <= 1e-9 * extent) nodes.constraint[n] |= c.fix;
  }
  for (const auto& [n, fix] : scene.node_constraints) nodes.constraint[n] |= fix;
  for (int n = 0; n < nn; ++n) {
    if (nodes.constraint[n] & kFixX) nodes.vx[n] = 0;
    if (nodes.constraint[n] & kFixY) nodes.vy[n] = 0;
    if (nodes.constraint[n] & kFixZ) nodes.vz[n] = 0;
  }
  for (int e = 0; e < ne; ++e) {
    elems.nodes[e] = mesh.hexes[e];
    elems.part[e] = mesh.elem_part[e];
    const PartModel& m = models[elems.part[e]];
    double x[8], y[8], z[8];
    hex_positions(nodes, mesh.hexes[e], x, y, z);
    const HexGeometry g = hex_geometry(x, y, z);
    if (!(g.volume > 0.0) || !hex_corners_positive(x, y, z))
      throw std::runtime_error("hexahedral mesher produced an inverted element");
    elems.volume0[e] = elems.volume[e] = g.volume;
    elems.mass[e] = m.density0 * g.volume;
    elems.temperature[e] = scene.parts[elems.part[e]].material.room_temperature;
    // Lumped mass, an eighth of the element's at each node: with one-point forces a uniform
    // stress then gives a uniform acceleration (the 2D reasoning, initial_state.cpp).
    for (int i = 0; i < 8; ++i) nodes.mass[mesh.hexes[e][i]] += 0.125 * elems.mass[e];
    elems.sound_speed[e] = reference_sound_speed(m);
  }
  s.node_live_elems.assign(nn, 0);
  for (int e = 0; e < ne; ++e)
    for (int n : elems.nodes[e]) s.node_live_elems[n]++;
  s.parts.assign(scene.parts.size(), PartRecord{});
  // Each node's force slots, in ascending element order (state_3d.hpp).
  s.node_slot_offset.assign(nn + 1, 0);
  for (int n = 0; n < nn; ++n) s.node_slot_offset[n + 1] = s.node_slot_offset[n] + s.node_live_elems[n];
  s.node_slots.resize(s.node_slot_offset[nn]);
  std::vector<int> fill(s.node_slot_offset.begin(), s.node_slot_offset.end() - 1);
  for (int e = 0; e < ne; ++e)
    for (int i = 0; i < 8; ++i) s.node_slots[fill[elems.nodes[e][i]]++] = 8 * e + i;
  s.slot_force.assign(48 * static_cast<std::size_t>(ne), 0.0);
  return s;
}

}  // namespace

Simulation3::Simulation3(const Scene3& scene, int threads)
    : scene_(scene),
      hourglass_{scene.solver.hourglass_coefficient},
      time_step_{scene.solver.cfl_safety, scene.solver.dt_collapse_ratio} {
  params_.models = part_models(scene.parts);
  for (const auto& part : scene.parts) params_.part_names.push_back(part.name);
  params_.viscosity.quadratic = scene.solver.bulk_viscosity_quadratic;
  params_.viscosity.linear = scene.solver.bulk_viscosity_linear;
  params_.failure = scene.solver.failure;
  state_ = initial_state_3d(scene_, params_.models);
  state_.threads = std::max(1, threads);
  contact_ = std::make_unique<PenaltyContact3>(state_.nodes, state_.elems, static_cast<int>(scene.parts.size()),
                                               scene.solver.contact_penalty, scene.solver.contact_damping,
                                               scene.solver.contact_closing_fraction);
  ParticleContactParams pc;
  pc.penalty_scale = scene.solver.particle_penalty;
  pc.friction = scene.solver.friction;
  pc.damping_ratio = scene.solver.particle_damping;
  pc.closing_fraction = scene.solver.contact_closing_fraction;
  particle_contact_ = std::make_unique<ParticleContact3>(pc, state_.threads);
  contact_->set_threads(state_.threads);
  if (params_.failure)
    failure_check_ =
        FailureCheck3(state_, params_.models, scene.solver.molten_conversion == MoltenConversion::released);
  for (const PlaneConstraint& c : scene.constraints) {
    mirror_x_ = mirror_x_ || (c.axis == 0 && c.value == 0.0 && (c.fix & kFixX));
    mirror_y_ = mirror_y_ || (c.axis == 1 && c.value == 0.0 && (c.fix & kFixY));
  }
}

void Simulation3::begin() {
  wall_start_ = std::chrono::steady_clock::now();
  State3& s = state_;
  double ke = 0;
  std::array<double, 3> p{};
  for (int n = 0; n < s.nodes.size(); ++n) {
    const double m = s.nodes.mass[n];
    ke += m * (s.nodes.vx[n] * s.nodes.vx[n] + s.nodes.vy[n] * s.nodes.vy[n] + s.nodes.vz[n] * s.nodes.vz[n]);
    p[0] += m * s.nodes.vx[n];
    p[1] += m * s.nodes.vy[n];
    p[2] += m * s.nodes.vz[n];
  }
  s.tally.kinetic = 0.5 * ke;
  s.tally.momentum = p;
  for (int n = 0; n < s.nodes.size(); ++n) s.parts[s.nodes.part[n]].impulse.initial += s.nodes.mass[n] * s.nodes.vz[n];
  result_.momentum0 = p;
  result_.initial_energy = s.tally.total();
  const double dt_elements = initial_hex_time_step(s, params_.viscosity);
  dt_ = dt_first_ = result_.min_dt = std::min(time_step_.cfl_safety * dt_elements, contact_->time_step_limit(s.nodes));
  result_.dt_first = dt_first_;
  // An element whose own step falls below this converts (LS-DYNA's TSMIN; the 2D rule).
  params_.erosion_dt = scene_.solver.erosion_dt_ratio * dt_elements;
  // Parts at rest that nothing reaches yet are left out until something does (SPEC §9).
  reach_size_ = scene_.mesh_size;
  if (!(reach_size_ > 0.0))
    for (int e = 0; e < s.elems.size(); ++e) {
      double x[8], y[8], z[8];
      hex_positions(s.nodes, s.elems.nodes[e], x, y, z);
      reach_size_ = std::max(reach_size_, hex_length(x, y, z, hex_geometry(x, y, z).volume));
    }
  s.dormant.init(scene_.solver.dormant_parts, s.nodes, static_cast<int>(scene_.parts.size()));
  wake_dormant_parts();
}

void Simulation3::wake_dormant_parts() {
  State3& s = state_;
  if (!s.dormant.any()) return;
  for (int p : s.dormant.wake(s.nodes, s.particles, dt_first_, reach_size_)) result_.woken.push_back({p, s.t});
}

bool Simulation3::stop(std::string reason) {
  result_.ok = false;
  result_.error = std::move(reason);
  return false;
}

bool Simulation3::step() {
  State3& s = state_;
  if (!result_.ok || s.t >= scene_.end_time * (1.0 - 1e-12)) return false;
  const double dt = std::min(dt_, scene_.end_time - s.t);
  calc_forces_for_hexes(s, hourglass_);
  contact_->apply(s.nodes, dt);
  // the first kick spans the first step: the initial velocities stand for v^{-1/2}, as in 2D
  const double dt_kick = result_.steps == 0 ? dt : 0.5 * (dt_last_ + dt);
  // The momentum budget (run_result.hpp): each contact's z force on each part times the kick it
  // enters the velocities with.
  for (int n = 0; n < s.nodes.size(); ++n)
    s.parts[s.nodes.part[n]].impulse.solid_contact += s.nodes.fz_contact[n] * dt_kick;
  particle_contact_->apply(s.particles, s.nodes, *contact_, dt, dt_first_);
  const std::vector<double>& face_z = particle_contact_->face_z_force_by_part();
  const std::vector<double>& pair_z = particle_contact_->pair_z_force_by_part();
  for (std::size_t p = 0; p < s.parts.size(); ++p) {
    if (p < face_z.size()) s.parts[p].impulse.particle_face += face_z[p] * dt_kick;
    if (p < pair_z.size()) s.parts[p].impulse.particle_particle += pair_z[p] * dt_kick;
  }
  advance_nodes_3d(s, dt_kick, dt);
  advance_particles_3d(s, dt_kick, dt, mirror_x_, mirror_y_);
  dt_last_ = dt;
  s.t += dt;
  ++result_.steps;
  wake_dormant_parts();
  const ElementUpdate update = update_hexes(s, params_, dt, failed_);
  if (!update.ok()) return stop(update.error);
  if (params_.failure) failure_check_.run(s, failed_);
  convert_failed_hexes(s, failed_, *contact_);
  const StepChoice next = next_time_step(
      {update.dt_min, contact_->time_step_limit(s.nodes), particle_contact_->time_step_limit()}, dt_first_, time_step_);
  if (!next.ok()) return stop(next.error);
  result_.step_tally.add(next);
  dt_ = next.dt;
  result_.min_dt = std::min(result_.min_dt, dt_);
  const double e = s.tally.total();
  if (std::abs(e - result_.initial_energy) > scene_.solver.energy_error_limit * result_.initial_energy)
    return stop("energy error beyond solver.energy_error_limit");
  if (result_.steps >= scene_.solver.max_steps) return stop("reached solver.max_steps");
  return true;
}

RunResult3 Simulation3::finish() {
  const State3& s = state_;
  result_.time = s.t;
  result_.final_dt = dt_;
  result_.final_energy = s.tally.total();
  result_.hourglass_energy = s.tally.hourglass_work;
  result_.contact_energy = s.tally.contact_work;
  result_.energy_error = result_.initial_energy > 0
                             ? std::abs(result_.final_energy - result_.initial_energy) / result_.initial_energy
                             : 0.0;
  result_.momentum = s.tally.momentum;
  result_.particles = s.particles.size();
  const double all_cycles = s.element_cycles + s.skipped_element_cycles;
  result_.skipped_element_cycles_fraction = all_cycles > 0 ? s.skipped_element_cycles / all_cycles : 0.0;
  result_.converted = s.converted;
  result_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  if (result_.steps > 0 && s.elems.size() > 0)
    result_.us_per_element_cycle = 1e6 * result_.wall_s / (double(result_.steps) * s.elems.size());
  return result_;
}

RunResult3 Simulation3::run() {
  begin();
  while (step()) {}
  return finish();
}

}  // namespace hvi
