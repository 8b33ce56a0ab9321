#pragma once
// The 3D formulation's cycle (issue 15): hexahedra with one-point integration and hourglass
// control, the axisymmetric path's materials, EOS, viscosity, time-step control and energy
// accounting, node-to-face penalty contact between parts (penalty_contact_3d.hpp), symmetry
// planes and rigid walls as velocity constraints, the failure criteria with their regularised
// damage (failure_check_3d.hpp) and conversion to DES spheres (conversion_3d.hpp) with their
// contact (particle_contact_3d.hpp). A Scene3 comes from a scene (scene_3d.hpp) or from code
// (tests); run_3d.hpp runs a scene through it with its measurements and outcome. Not here yet:
// SPH particles, dormant parts, field output.
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "element_forces_3d.hpp"
#include "element_update_3d.hpp"
#include "failure_check_3d.hpp"
#include "hex_mesher.hpp"
#include "particle_contact_3d.hpp"
#include "penalty_contact_3d.hpp"
#include "scene.hpp"
#include "state_3d.hpp"
#include "time_step_control.hpp"

namespace hvi {

// Nodes on the plane x_axis = value (within 1e-9 of the mesh's extent) get the velocity
// components in `fix` held at zero: a symmetry plane fixes its normal component, a frictionless
// rigid wall too, a confined side its normal.
struct PlaneConstraint {
  int axis = 0;  // 0 x, 1 y, 2 z
  double value = 0;
  std::uint8_t fix = kFree3;
};

struct Scene3 {
  std::string name;
  std::vector<PartSpec> parts;  // material, EOS and strength of each part (its geometry is in `mesh`)
  std::vector<std::array<double, 3>> velocity;  // initial velocity of each part (m/s)
  Mesh3 mesh;
  std::vector<PlaneConstraint> constraints;
  std::vector<std::pair<int, std::uint8_t>> node_constraints;  // (node, fixed components), e.g. a plate's held rim
  // cfl_safety, viscosity, hourglass_coefficient, contact_penalty, contact_damping,
  // contact_closing_fraction, energy_error_limit, dt_collapse_ratio, max_steps
  SolverSpec solver;
  double end_time = 0;  // s
  double mesh_size = 0;  // m, for the dormant parts' reach (0: the largest element's length)
};

struct RunResult3 {
  bool ok = true;
  std::string error;
  long steps = 0;
  double time = 0, dt_first = 0, min_dt = 0, final_dt = 0;
  double initial_energy = 0, final_energy = 0, energy_error = 0;  // J; |E - E0| / E0
  double hourglass_energy = 0, contact_energy = 0;  // J
  std::array<double, 3> momentum0{}, momentum{};  // kg m/s
  int particles = 0;
  ConversionCounts converted;
  // which constraint set each step (what the run's cost went to), and the steps against the
  // elements' own (time_step_control.hpp)
  StepTally step_tally;
  double skipped_element_cycles_fraction = 0;  // element updates left out (dormant parts) / all
  std::vector<std::pair<int, double>> woken;  // (part, time) each dormant part woke
  double wall_s = 0, us_per_element_cycle = 0;
};

class Simulation3 {
 public:
  // threads: workers of the element loops (the run is the same for every count; State3::threads)
  explicit Simulation3(const Scene3& scene, int threads = 1);
  void begin();
  bool step();  // false once the run has ended (end time or an error)
  RunResult3 finish();
  RunResult3 run();
  const State3& state() const { return state_; }
  double dt() const { return dt_; }  // the step just taken (then the next one's)
  State3& state() { return state_; }

 private:
  bool stop(std::string reason);
  void wake_dormant_parts();
  Scene3 scene_;
  HourglassParams hourglass_;
  ElementUpdateParams params_;
  TimeStepParams time_step_;
  State3 state_;
  std::unique_ptr<PenaltyContact3> contact_;
  std::unique_ptr<ParticleContact3> particle_contact_;
  FailureCheck3 failure_check_;
  FailedElements failed_;
  bool mirror_x_ = false, mirror_y_ = false;  // symmetry planes the particles turn at
  RunResult3 result_;
  double dt_ = 0, dt_first_ = 0, dt_last_ = 0, reach_size_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
};

}  // namespace hvi
