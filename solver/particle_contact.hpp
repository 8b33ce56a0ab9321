#pragma once
// Contact of discrete particles (rings of the axisymmetric model) with each other and with the
// element surfaces (SPEC §1): linear spring–dashpot normal force F_n = max(0, k delta - c v_n),
// k = s m* / dt_k^2 (the soft-constraint scaling of the solid contact, with a fixed reference
// step dt_k, so the step stays stable whatever the masses and no feedback stiffens it), c = 2 zeta sqrt(m* k), and Coulomb friction |F_t| <= mu F_n
// (static = dynamic), capped so it never reverses the tangential slip within one step.
// Forces are per radian on both sides, equal and opposite: axial momentum is conserved exactly.
// Neighbours come from a uniform bucket grid rebuilt each step, so the cost is linear in the
// number of particles.
// A particle is born where its element was, squeezed between neighbours: at its nominal radius
// it would overlap them, and the springs would release energy that no work stored (measured: the
// particles then gained ~10% of the impact energy in a 6.7 km/s run). So a particle's contact
// radius is fitted to the free space around it when it is born and grows back to nominal only
// into free space; overlaps then only ever come from motion, and the contact work balances.
#include <algorithm>
#include <limits>
#include <vector>

#include "penalty_contact.hpp"
#include "stores.hpp"

namespace hvi {

struct ParticleContactParams {
  double penalty_scale = 0.1;
  double friction = 0.01;
  double damping_ratio = 1.0;  // SolverSpec::particle_damping
  double closing_fraction = 0.4;
  // Springs between particles. Off with solver.particle_kind "sph": every particle is then an SPH
  // particle, and SPH particles interact with each other as a continuum (sph_coupling.hpp), not
  // through contact; their contact with the element faces stays.
  bool particle_pairs = true;
  // SolverSpec::face_load_split "mass": a particle's force on a face goes to its nodes a and b in
  // the ratio N_a m_a : N_b m_b (N the linear shape functions at the contact point), and the face
  // point the particle meets moves with the same weights, so the contact's power is the work the
  // nodes receive. Either way the force on the nodes sums to the particle's: momentum is exact.
  bool mass_weighted_face_load = false;
};

class ParticleContact {
 public:
  explicit ParticleContact(ParticleContactParams params) : params_(params) {}

  // Adds contact forces to particles.fr/fz and to the nodes of the faces they touch (recording the
  // nodes' share in fr_contact/fz_contact like the solid contact). Returns the work rate bookkeeping
  // is done by the caller through the recorded forces. Returns the number of touching pairs.
  // dt_stiffness sets k = s m* / (dt_stiffness c)^2, c the finer particle's contact_time_scale.
  int apply(ParticleStore& particles, NodeStore& nodes, const PenaltyContact& surfaces, double dt, double dt_stiffness);

  // Faces exposed by a conversion at (r, z) (the converted cell's edges, within `reach`): particles
  // there may refit their radius downwards once, so a new face does not start inside one.
  void note_new_faces(double r, double z, double reach) { new_faces_.push_back({r, z, reach}); }

  // Largest step for which no approaching particle closes more than closing_fraction of its radius
  // (measured on the pairs found close in the last apply()).
  double time_step_limit() const { return dt_limit_; }

  // Axial contact force on each part's material in the last apply() (per radian), from particle–face
  // and from particle–particle contact. Pairs within one part cancel; over all parts each sums to zero.
  const std::vector<double>& face_axial_force_by_part() const { return face_axial_by_part_; }
  const std::vector<double>& pair_axial_force_by_part() const { return pair_axial_by_part_; }

 private:
  void build_particle_grid(const ParticleStore& particles);
  void build_face_grid(const NodeStore& nodes, const PenaltyContact& surfaces);
  int particle_pairs(ParticleStore& particles, double dt);
  void fit_radii(ParticleStore& particles, const NodeStore& nodes, const PenaltyContact& surfaces);
  double face_clearance(const ParticleStore& particles, int i, const NodeStore& nodes,
                        const PenaltyContact& surfaces) const;
  double dt_stiffness_ = 0;
  int particle_faces(ParticleStore& particles, NodeStore& nodes, const PenaltyContact& surfaces, double dt);

  // Overlap a particle may have in a contact: what it had last step plus what its closing motion
  // over this step can add. More than that was not produced by motion.
  // (The positions now were reached with the current velocities over the *previous* step.)
  double earned_overlap(int i, double closing, double /*dt*/) const {
    return last_overlap_[i] + std::max(0.0, closing) * previous_dt_ * 1.01;
  }
  void note_overlap(int i, double overlap) { this_overlap_[i] = std::max(this_overlap_[i], overlap); }
  static void shrink(ParticleStore& P, int i, double by) {
    P.radius[i] = std::max(0.05 * P.nominal_radius[i], P.radius[i] - by);
  }

  ParticleContactParams params_;
  std::vector<double> last_overlap_, this_overlap_;  // per particle: its deepest contact
  // per particle: the face it pressed on last step / this step (part << 32 | segment; -1: none)
  std::vector<long long> last_face_, this_face_;
  double previous_dt_ = 0, current_dt_ = 0;
  double loaded_spring_time_ = 0;  // this step: the shortest spring time of a touching contact
  std::vector<std::array<double, 3>> new_faces_;
  std::vector<std::uint8_t> may_shrink_;
  double dt_limit_ = std::numeric_limits<double>::max();
  std::vector<double> face_axial_by_part_, pair_axial_by_part_;
  // particle grid
  double p_cell_ = 0, p_r0_ = 0, p_z0_ = 0;
  int p_nr_ = 0, p_nz_ = 0;
  std::vector<int> p_start_, p_items_, p_fill_;
  std::vector<int> p_slot_, p_cell_of_;  // per particle: its place in p_items_, its cell
  // face grid over every part's surface segments: (part, segment) pairs
  double f_cell_ = 0, f_r0_ = 0, f_z0_ = 0;
  int f_nr_ = 0, f_nz_ = 0;
  std::vector<int> f_start_, f_fill_;
  std::vector<std::array<int, 2>> f_items_;  // (part, segment index)
};

}  // namespace hvi
