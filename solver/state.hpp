#pragma once
// Everything a run carries from one cycle to the next (LULESH's Domain): the three stores, the
// time, what each part has received and lost, the energy tallies the loops accumulate, which
// parts are dormant, and the contacts' memory. The phases read and write it; outcome,
// measurements and output only read it. Dimension-free: the 3D formulation keeps this layout.
#include <array>
#include <memory>
#include <vector>

#include "dormant_parts.hpp"
#include "particle_contact.hpp"
#include "penalty_contact.hpp"
#include "sph_particles.hpp"
#include "stores.hpp"

namespace hvi {

// Axial momentum a part started with, and the impulse received through each kind of contact
// (per radian; RunResult::momentum_budget reports them full-body).
struct PartImpulse {
  double initial = 0, solid_contact = 0, particle_face = 0, particle_particle = 0;
};

struct PartRecord {
  std::array<double, 3> converted_mass{};  // per radian, indexed by FailureMode
  PartImpulse impulse;
};

// The ledger's terms as the loops accumulate them, per radian (energy_ledger.hpp turns them into
// full-body joules).
struct EnergyTally {
  double kinetic = 0;
  double internal = 0;  // mean of the internal energies at n and n+1 (element_update.cpp)
  double internal_end_of_step = 0;  // at n+1
  double hourglass_work = 0;
  double contact_work = 0;  // absorbed by every contact force
  double particle_contact_work = 0;  // the particles' side of contact_work
  double particle_energy = 0;  // internal energy carried by particles (SPH: the mean of n and n+1)
  double eroded = 0;  // kinetic energy lost by conversion (node shares -> one velocity)
  double momentum_z = 0;
};

// Elements converted to particles, and why (RunResult: converted_elements, converted_by_*).
struct ConversionCounts {
  int elements = 0;
  int by_distortion = 0;  // without a failure criterion: the safeguards below, or on request
  int folded = 0, crushed = 0, small_step = 0, no_sound_speed = 0;
  // SPH particles a safeguard made intact (sph_materials.hpp) that a failure criterion fractured later.
  int sph_fractured_later = 0;
};

struct State {
  NodeStore nodes;
  ElementStore elems;
  ParticleStore particles;
  // With solver.particle_kind "sph": the SPH state of each particle, index-aligned with
  // `particles`, which keeps the positions, velocities and masses (sph_coupling.hpp); else empty.
  SphParticleStore sph;
  std::vector<int> node_live_elems;  // live elements around each node

  double t = 0;  // s from the start of the run
  double t_impact = 0;  // first contact (SPEC §3 measures time from it)

  std::vector<PartRecord> parts;  // scene order
  DormantParts dormant;
  EnergyTally tally;
  ConversionCounts converted;
  double element_cycles = 0, skipped_element_cycles = 0;  // element updates made / left out (dormant)

  // The contacts' memory (spring forces, surfaces, fitted radii) evolves with the state.
  std::unique_ptr<PenaltyContact> solid_contact;
  std::unique_ptr<ParticleContact> particle_contact;

  double converted_mass(int part, FailureMode mode) const { return parts[part].converted_mass[static_cast<int>(mode)]; }
};

}  // namespace hvi
