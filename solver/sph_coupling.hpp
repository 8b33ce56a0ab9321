#pragma once
// SPH debris in the cycle (issue 13, second slice; docs/solver.md "SPH debris in the cycle"). With
// solver.particle_kind "sph" every converted element is a particle of the ParticleStore, as with
// DES (so contact with the element faces, the measurements, the outcome monitor and the field
// output see it unchanged), and also an SPH particle in State::sph, index-aligned with it. The
// ParticleStore owns the kinematics (positions, velocities, masses); the SPH store keeps the
// material state (density, stress, plastic strain, temperature, internal energy, sound speed) and
// copies of the kinematics that its loops read, refreshed here each phase. Two stores rather than
// one: the SPH core (sph_axisymmetric.hpp) and its tests stay independent of the contact fields.
//
// A cycle with SPH particles (simulation.cpp):
//   calc_sph_forces      at x^n from sigma^n: the SPH pair forces (equal and opposite) and hoop
//                        term, beside the contact forces of the same x^n;
//   advance_particles    one kick with contact + SPH forces, one drift (nodal_update.cpp);
//   update_sph_particles the rates on the half-step geometry, the material update to n+1, the
//                        SPH particles' stable step and their internal energy for the ledger;
//   conversion           new SPH particles take their element's state (conversion.cpp), and
//   add_sph_particles    gives them smoothing lengths, pressure, sound speed and stable step.
// The elements and the SPH particles meet only through the particle–face contact, which is
// pairwise, so the coupling conserves momentum exactly. A particle a failure criterion made is
// fractured material (pressure in compression, no tension, no strength; docs/solver.md "SPH debris
// that runs"); one a distortion safeguard made keeps its element's models until the criteria
// fracture it (sph_materials.hpp; docs/solver.md "Intact SPH particles").
#include <limits>
#include <string>
#include <vector>

#include "part_model.hpp"
#include "sph_axisymmetric.hpp"
#include "state.hpp"

namespace hvi {

class SphCoupling {
 public:
  explicit SphCoupling(const std::vector<PartModel>& models, SphParams params = {});

  // The SPH forces on every particle at x^n (per radian), and their axial share by part as
  // particle–particle impulse over dt (the momentum budget). Returns an error, or empty.
  std::string calc_sph_forces(State& s, double dt);
  const double* force_r() const { return fr_.data(); }
  const double* force_z() const { return fz_.data(); }
  // Each SPH ring's smallest radius (sph_axis_radius), where the drift reflects it.
  const double* axis_radius() const { return axis_radius_.data(); }

  // After advance_particles moved the particles to x^{n+1} with v^{n+1/2}: the material update.
  // Sets the ledger's particle_energy to the SPH particles' internal energy (the mean of n and
  // n+1, as the elements'), copies temperature and energy into the ParticleStore (field output),
  // and returns an error, or empty.
  std::string update_sph_particles(State& s, double dt);

  // Particles made by conversion since the last call (or before the run began: a scene that
  // starts with converted elements): their smoothing length, pressure, sound speed, and the
  // stable step they allow.
  void add_sph_particles(State& s);

  // The SPH particles' stable step for the next cycle (infinite while there are none).
  double time_step_limit() const { return dt_limit_; }

 private:
  void copy_kinematics(State& s) const;

  SphMaterials materials_;
  SphParams params_;
  SphWorkspace work_;
  std::vector<double> fr_, fz_, axis_radius_;
  double dt_limit_ = std::numeric_limits<double>::infinity();
  int initialised_ = 0;  // SPH particles [0, initialised_) have their smoothing length and state
};

}  // namespace hvi
