#pragma once
// Contact of DES spheres with each other and with the element faces in 3D (issue 15; SPEC §1):
// a spring-dashpot normal force with Coulomb friction, as particle_contact.hpp in 2D, with
// k = s m* / dt_k^2 (dt_k the run's first step) and c = 2 zeta sqrt(k m*). The spring is
// incremental, as the solid contact's: F = max(0, F_prev + k d(delta)), started at a contact's
// first step from the pair's own closing motion over that step. A particle is born where its
// element was, touching or overlapping its neighbours; the overlap it is born with then stores
// no energy and releases none, which the 2D rings need a fitted radius for (its measurements:
// ~10% of a 6.7 km/s impact's energy released otherwise). Forces are equal and opposite (the
// face's share to its nodes by their weights): momentum is exact. Neighbours come from uniform
// bucket grids rebuilt each step.
//
// Threads (issue 15, item 4): each loop first finds every particle's contacts and their forces in
// parallel (reading the state only; each particle writes its own slots), then adds the forces in
// particle order on one thread, so every sum is made in the same order for any thread count: a
// run is the same to the bit on 1 or N threads (state_3d.hpp).
#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "particle_contact.hpp"
#include "penalty_contact_3d.hpp"
#include "penalty_spring.hpp"
#include "state_3d.hpp"

namespace hvi {

class ParticleContact3 {
 public:
  explicit ParticleContact3(ParticleContactParams params, int threads = 1) : params_(params), threads_(threads) {}

  // Adds the contact forces to particles.f* and to the touched faces' nodes (their share also in
  // nodes.f*_contact). dt: the step about to be taken; dt_stiffness sets k. Returns the number of
  // touching pairs (particle-particle and particle-face).
  int apply(ParticleStore3& particles, NodeStore3& nodes, const PenaltyContact3& surfaces, double dt,
            double dt_stiffness);

  // No approaching particle closes more than closing_fraction of its radius on a neighbour or a
  // face in one step (measured on the pairs found close in the last apply()).
  double time_step_limit() const { return dt_limit_; }

  // The z component of the forces of the last apply() on each part (its particles, and for the
  // particle-face contact its faces' nodes too), for the momentum budget (run_result.hpp).
  const std::vector<double>& face_z_force_by_part() const { return face_z_by_part_; }
  const std::vector<double>& pair_z_force_by_part() const { return pair_z_by_part_; }

 private:
  using Spring = SpringState;
  void build_particle_grid(const ParticleStore3& P, double r_max, const double lo[3], const double hi[3]);
  void build_face_grid(const NodeStore3& nodes, const PenaltyContact3& surfaces, double pad,
                       const double particles_lo[3], const double particles_hi[3]);
  int particle_pairs(ParticleStore3& P, double dt);
  int particle_faces(ParticleStore3& P, NodeStore3& nodes, const PenaltyContact3& surfaces, double dt);
  // The normal force of a spring now at `overlap`, `closing` its closing speed (> 0 approaching).
  double spring_force(const Spring* previous, Spring& now, double overlap, double closing, double m_reduced,
                      double dt) const {
    return incremental_spring_force(previous, now, overlap, closing, k_over_m_ * m_reduced, m_reduced,
                                    params_.damping_ratio, dt);
  }
  // Adds the normal force fn along n and Coulomb friction against the tangential slip of the
  // relative velocity u (capped so it cannot reverse the slip within a step) to f.
  void contact_force(double fn, const double n[3], const double u[3], double closing, double m_reduced, double dt,
                     double f[3]) const;

  ParticleContactParams params_;
  int threads_ = 1;
  double k_over_m_ = 0;  // s / dt_k^2
  double dt_limit_ = std::numeric_limits<double>::max();
  std::unordered_map<std::uint64_t, Spring> pairs_prev_, pairs_now_;  // (i << 32 | j), i < j
  // per particle: the face it pressed on (its two opposite corners' ids; -1 none) and its spring,
  // last step and this step (one face at a time, as a node in the solid contact)
  std::vector<std::int64_t> face_key_prev_, face_key_now_;
  std::vector<Spring> face_prev_, face_now_;
  // particle grid
  double p_cell_ = 0, p_lo_[3] = {};
  int p_n_[3] = {};
  std::vector<int> p_start_, p_items_;
  // face grid over every part's faces: (part, face) pairs
  double f_cell_ = 0, f_lo_[3] = {};
  int f_n_[3] = {};
  std::vector<int> f_start_;
  std::vector<std::array<int, 2>> f_items_;
  // per part and face: its centroid and the largest distance from it to a corner, so that a
  // sphere out of a face's reach is passed over before the face's four triangles are looked at
  std::vector<std::vector<std::array<double, 4>>> f_sphere_;
  std::vector<double> f_diagonal_;  // build_face_grid: each near face's diagonal (-1: far), per part
  // What the parallel halves found, per particle, for the ordered halves to add.
  struct PairForce {
    int j;
    std::uint64_t key;
    Spring now;
    double f[3];
  };
  std::vector<std::vector<PairForce>> pair_forces_;  // per particle i: its touching j > i, in grid order
  struct FaceForce {
    int part = -1, face = -1;  // none: part < 0
    double w[4];
    double f[3];
  };
  std::vector<FaceForce> face_forces_;
  std::vector<double> face_z_by_part_, pair_z_by_part_;
};

}  // namespace hvi
