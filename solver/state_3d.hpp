#pragma once
// The 3D formulation's state (issue 15): its stores (stores_3d.hpp) with everything a run carries
// from one cycle to the next, as State in 2D.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "state.hpp"
#include "stores_3d.hpp"

namespace hvi {

// The energy terms the loops accumulate (full-body joules; the ledger of energy_ledger.hpp in 3D).
struct EnergyTally3 {
  double kinetic = 0;  // nodes and particles
  double internal = 0;  // mean of the internal energies at n and n+1
  double internal_end_of_step = 0;
  double hourglass_work = 0;
  double contact_work = 0;  // absorbed by the contact forces (solid and particle)
  double eroded = 0;  // kinetic energy lost by conversion (node shares -> one velocity)
  double particle_energy = 0;  // internal energy carried by particles
  std::array<double, 3> momentum{};
  double total() const { return kinetic + internal + particle_energy + hourglass_work + contact_work + eroded; }
};

struct State3 {
  // Worker threads of the element loops (Simulation3's argument). Each element writes its nodal
  // forces to its own slots and each node sums its slots in ascending element order; the update's
  // sums are reduced in element order too: a run is the same, to the bit, for every thread count.
  int threads = 1;
  std::vector<int> node_slot_offset, node_slots;  // CSR: the slots (element * 8 + corner) at each node
  std::vector<double> slot_force;  // per slot: f, then its hourglass share (6 doubles)
  std::vector<double> element_energy, element_dt;  // per element, this step's (update_hexes)
  NodeStore3 nodes;
  HexElementStore elems;
  ParticleStore3 particles;
  std::vector<int> node_live_elems;  // live elements around each node
  std::vector<PartRecord> parts;  // converted mass per failure mode (the impulses stay unused in 3D)
  ConversionCounts converted;
  DormantParts dormant;  // parts at rest that nothing has reached yet (SPEC §9): left out of the loops
  double element_cycles = 0, skipped_element_cycles = 0;  // element updates made / left out (dormant)
  double t = 0;
  EnergyTally3 tally;
};

}  // namespace hvi
