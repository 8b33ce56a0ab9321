#pragma once
// The explicit Lagrangian time loop for the axisymmetric formulation (STYLE.md: LULESH's cycle).
// Central differences: forces at x^n from the stress at n; velocities to n+1/2; positions to n+1;
// then the elements' rates on the half-step geometry, stress, EOS and energy to n+1, and the next
// stable step.
#include <chrono>
#include <memory>
#include <vector>
#include <string>

#include "artificial_viscosity.hpp"
#include "equation_of_state.hpp"
#include "field_writer.hpp"
#include "particle_contact.hpp"
#include "outcome.hpp"
#include "penalty_contact.hpp"
#include "run_result.hpp"
#include "scene.hpp"
#include "section_view.hpp"
#include "solver.hpp"
#include "state.hpp"
#include "strength.hpp"

namespace hvi {

struct PartModel {
  EosModel eos;
  StrengthModel strength;
  double density0 = 0;
  double shear_modulus = 0;
  double cockcroft_latham_wc = 0;  // Pa
  double critical_temperature = 0; // K
};

class Simulation {
 public:
  Simulation(const Scene& scene, const RunOptions& options);
  RunResult run();  // begin(); while (step()); finish()

  // The same, one cycle at a time (tests probe the state between cycles).
  void begin();
  bool step();
  RunResult finish();
  double time() const { return t_; }
  double time_of_impact() const { return t_impact_; }
  double particle_contact_work() const { return 2.0 * 3.141592653589793 * particle_contact_work_; }
  HistorySample finish_preview() const { HistorySample h; h.time = t_; h.dt = dt_; h.energy = ledger(); return h; }

  // Read access for measurements and tests.
  const NodeStore& nodes() const { return nodes_; }
  const ElementStore& elements() const { return elems_; }
  const ParticleStore& particles() const { return particles_; }
  // Write access for tests that construct a state (e.g. a detached fragment) and judge it; never
  // used by the solver's own code paths.
  NodeStore& nodes_for_test() { return nodes_; }
  ParticleStore& particles_for_test() { return particles_; }
  // Converts the given live elements to particles now (as if they had failed by distortion).
  // Tests use it to check conservation through conversion.
  void convert_elements(const std::vector<int>& elements);
  // Converted mass (per radian) by failure mode, for the measurements.
  double converted_mass(int part, FailureMode mode) const;
  const Scene& scene() const { return scene_; }
  SectionView section_view(double t) const;

 private:
  void initialise();
  double initial_time_step();
  void calc_forces_for_elems();
  void calc_contact_forces(double dt);
  void advance_nodes(double dt);
  void advance_particles(double dt);
  // Failed elements leave the mesh as particles (SPEC §1); the one place touching both stores.
  void convert_failed_elems();
  // Returns the smallest element step, or a negative value if the update failed (failure_ says why).
  double update_elems(double dt);
  EnergyLedger ledger() const;
  void record_history(double t, double dt);
  void write_snapshot(double t);
  void write_due_snapshots();
  void write_picture(double t);
  void fail(std::string reason);

  const Scene& scene_;
  RunOptions options_;
  std::vector<PartModel> models_;
  ViscosityParams viscosity_;
  double hourglass_kappa_ = 0.1;
  int particle_split_ = 1;  // particles per element along each of r and z (solver.particles_per_element = n^2)
  NodeStore nodes_;
  ElementStore elems_;
  ParticleStore particles_;
  std::vector<int> node_live_elems_;   // live elements around each node
  std::vector<int> failed_;            // elements that failed this step, converted after the update
  std::vector<FailureMode> failed_mode_;
  std::vector<std::array<double, 3>> converted_by_part_;  // per part: mass by FailureMode
  std::unique_ptr<PenaltyContact> contact_;
  std::unique_ptr<ParticleContact> particle_contact_;
  std::unique_ptr<FieldWriter> writer_;
  std::unique_ptr<OutcomeMonitor> outcome_;  // shield scenes only
  double next_outcome_check_ = 0;
  std::string early_stop_;                   // why the run stopped before its end time
  bool cancelled_ = false;                   // RunOptions::cancelled said stop
  // Dormant parts (SPEC §9: no stepping of parts that nothing touches yet): a part at rest and
  // unstressed, with no other material within reach of its bounding box, is left out of the
  // element and node loops; it is exactly in its initial state, so skipping it changes nothing.
  struct DormantPart { double r0, r1, z0, z1; };  // bounding box
  std::vector<char> dormant_;                // per part
  std::vector<DormantPart> dormant_box_;     // per part
  int dormant_count_ = 0;
  double skipped_element_cycles_ = 0, element_cycles_ = 0;
  void init_dormant_parts();
  void wake_dormant_parts();                 // wakes any part that foreign material approaches
  // ledger accumulated by the loops (per radian)
  double kinetic_ = 0, internal_ = 0, internal_end_of_step_ = 0, hourglass_work_ = 0, contact_work_ = 0, momentum_z_ = 0;
  double particle_contact_work_ = 0;  // the particles' side of contact_work_
  double particle_energy_ = 0;  // internal energy carried by particles
  // Axial momentum budget per part (per radian): momentum at the start, and the impulse received
  // through each kind of contact (RunResult::momentum_budget).
  struct PartImpulse { double initial = 0, solid_contact = 0, particle_face = 0, particle_particle = 0; };
  std::vector<PartImpulse> impulse_;
  std::vector<PartMomentumBudget> momentum_budget() const;
  double eroded_ = 0;           // kinetic energy lost by conversion (node shares -> one velocity)
  std::string failure_;
  RunResult result_;
  // time loop
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall_start_, loop_start_, last_progress_;
  double t_ = 0, t_impact_ = 0, t_end_ = 0, dt_ = 0, dt_first_ = 0, min_dt_ = 0, next_history_ = 0;
  double energy0_ = 0, momentum0_ = 0;
  double erosion_dt_ = 0;  // element step below which a failing run converts the element
  long steps_ = 0;
  std::vector<double> snapshot_times_;
  std::size_t next_snapshot_ = 0;
  int picture_count_ = 0;
};

}  // namespace hvi
