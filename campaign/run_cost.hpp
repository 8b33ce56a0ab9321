#pragma once
// What a run or a campaign will cost, estimated from its resolved scene before anything is built or
// queued (issue 14): `hvi run` and `hvi campaign` refuse work whose memory exceeds the machine's,
// and `hvi serve` refuses work above its budget, each with the estimate in the message. Nothing is
// meshed or allocated: the counts are the mesher's rules worked out in closed form (the sphere's
// from a small reference sphere, scaled), so an absurd request costs no more to refuse than a
// sensible one.
//
// The figures, against measured runs (tests/test_run_cost.cpp; docs/scene-format.md "Cost"):
// - elements and nodes: those build_mesh makes, within 1%;
// - particles: a bound, every element converted into solver.particles_per_element particles;
// - steps: the simulated span over the CFL step of the mesh at rest, scaled up with the impact
//   speed for the shock, which shrinks the step (compression raises the sound speed and shortens
//   the elements: impact_step_slowdown); over the whole span, so a shield run that stops when
//   decided (classify.stop_when_decided) usually takes far fewer;
// - memory: the peak resident size, from per-element and per-neighbour sizes measured on this
//   solver (the non-local failure average holds (1 + l/h)^2 neighbours per element finer than its
//   regularisation length l).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign_spec.hpp"
#include "config_error.hpp"
#include "scene.hpp"

namespace hvi {

// The shock shrinks the step: steps = span / (CFL step at rest) x (1 + this x V / c), V the fastest
// part's speed and c the slowest sound speed. Fitted to measured runs (docs/scene-format.md, "Cost"):
// steps over (span / step at rest) were 1.07 at 0.3 km/s and 1.5-7.6 at 7 km/s (the higher figures
// for the first microseconds of a fine mesh, the lower for a Whipple's long debris flight).
inline constexpr double impact_step_slowdown = 4.0;
// Wall time of one element-step on one core (bench_impact: 0.29-0.34 us per element per cycle):
// only to say an estimate in hours; budgets are in element-steps, which do not depend on the machine.
inline constexpr double seconds_per_element_step = 0.3e-6;

struct RunCost {
  double elements = 0;  // of the initial mesh
  double nodes = 0;
  double particles_bound = 0;  // every element converted
  double first_dt_s = 0;  // the CFL step of the mesh at rest
  double span_s = 0;  // simulated time: from the run's start (gap / V before impact) to time.end_us
  double steps = 0;  // span / first_dt x the impact's slowdown, at most solver.max_steps
  double element_steps = 0;  // elements x steps: the work
  double memory_bytes = 0;  // peak resident memory

  double cpu_hours() const { return element_steps * seconds_per_element_step / 3600.0; }
};

// The estimate of one validated scene.
RunCost estimate_run_cost(const Scene& scene);

// A campaign: every velocity's search at its costliest run, over the most runs the search can make.
struct CampaignCost {
  RunCost costliest_run;  // the largest run (element-steps) over velocities and the bracket
  double run_memory_bytes = 0;  // the largest memory of any of its runs
  double runs_bound = 0;  // the most runs the searches make (mesh check included)
  double element_steps = 0;  // the sum over velocities of runs x that velocity's costliest run
};

CampaignCost estimate_campaign_cost(const CampaignSpec& spec);

// What a server accepts (hvi serve --max-run-cost, --max-campaign-cost, --max-run-memory-mb).
struct CostBudget {
  double max_run_element_steps = 1e10;  // about 1 h of one core
  double max_campaign_element_steps = 2e11;  // about 17 h of one core
  double max_run_memory_bytes = 4096e6;  // 4096 MB
};

// Which bound the estimate exceeds, as the error to answer: the field is the one to change
// (mesh.size_mm for memory, or for work on an ordinary span; time.end_us when the span is what makes
// the work too much; for a campaign shield_mesh_mm, shield.time.end_us or velocities_km_s), the
// message gives the estimate and the bound. nullopt within budget.
std::optional<ConfigError> over_budget(const RunCost& cost, const CostBudget& budget);
std::optional<ConfigError> over_budget(const CampaignCost& cost, const CostBudget& budget);

// "needs about 17.2 GB of memory, more than this machine's 8.2 GB (MemTotal)" when `bytes` exceeds
// the machine's memory (/proc/meminfo); nullopt when it does not, or when that cannot be read.
std::optional<std::string> beyond_machine_memory(double bytes);

// "4.1e+07 elements (nodes 4.1e+07, at most 4.1e+07 particles), 1.2e+05 steps of 0.97 ns over
// 30 us, 4.9e+12 element-steps (about 410 h of one core), 17.2 GB"
std::string describe(const RunCost& cost);
std::string describe(const CampaignCost& cost);

nlohmann::json to_json(const RunCost& cost);
nlohmann::json to_json(const CampaignCost& cost);

}  // namespace hvi
