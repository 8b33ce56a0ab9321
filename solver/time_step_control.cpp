#include "time_step_control.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "axisymmetric_quad.hpp"
#include "run_result.hpp"

namespace hvi {

void record_step_tally(const StepTally& tally, RunResult& result) {
  result.steps_limited_by = tally.limited_by;
  result.steps_over_element_cfl = tally.ratio.steps_ratio();
  result.steps_within_1_5_element_cfl = tally.ratio.fraction_within_1_5();
  result.worst_step_vs_element_cfl = tally.ratio.worst;
}

const char* describe(StepLimiter limiter) {
  switch (limiter) {
    case StepLimiter::element: return "an element";
    case StepLimiter::solid_contact: return "solid contact closing speed";
    case StepLimiter::particle_contact: return "particle contact closing speed";
    case StepLimiter::sph_particles: return "an SPH particle";
  }
  return "";
}

StepChoice next_time_step(const StepConstraints& c, double dt_first, const TimeStepParams& params) {
  const double dt_elements = params.cfl_safety * c.element;
  // The SPH step already carries its own Courant number (SphParams::courant).
  const double dt_next = std::min({dt_elements, c.solid_contact, c.particle_contact, c.sph_particles});
  StepChoice choice;
  choice.limited_by = dt_next == dt_elements          ? StepLimiter::element
                      : dt_next == c.solid_contact    ? StepLimiter::solid_contact
                      : dt_next == c.particle_contact ? StepLimiter::particle_contact
                                                      : StepLimiter::sph_particles;
  if (!(dt_next > 0.0) || std::isnan(dt_next)) {
    choice.error = "time step is not finite";
    return choice;
  }
  if (dt_next < params.dt_collapse_ratio * dt_first) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "time step collapsed to %.3g s (%.3g of the first step), limited by ", dt_next,
                  dt_next / dt_first);
    choice.error = std::string(buf) + describe(choice.limited_by);
    return choice;
  }
  // Once the limiting element converts, or only particles in free flight remain, the step may grow
  // back, but never beyond twice the first.
  choice.dt = std::min(dt_next, 2.0 * dt_first);
  choice.dt_elements = std::min(dt_elements, 2.0 * dt_first);
  return choice;
}

double initial_element_time_step(const State& s, const ViscosityParams& viscosity) {
  const NodeStore& nodes = s.nodes;
  const ElementStore& elems = s.elems;
  double dt_min = std::numeric_limits<double>::max();
  for (int e = 0; e < elems.size(); ++e) {
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = nodes.r[elems.nodes[e][i]];
      z[i] = nodes.z[elems.nodes[e][i]];
    }
    const QuadGeometry g = quad_geometry(r, z);
    dt_min = std::min(dt_min, element_time_step(viscosity, quad_length(r, z, g.area), elems.sound_speed[e], 0.0));
  }
  return dt_min;
}

}  // namespace hvi
