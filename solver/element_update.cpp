#include "element_update.hpp"

#include <cmath>
#include <limits>

#include "axisymmetric_quad.hpp"
#include "failure.hpp"
#include "material_point.hpp"
#include "printf_string.hpp"
#include "sound_speed.hpp"

namespace hvi {

ElementUpdate update_elems(State& s, const ElementUpdateParams& params, double dt, FailedElements& failed) {
  NodeStore& nodes = s.nodes;
  ElementStore& elems = s.elems;
  const int ne = elems.size();
  const double* xr = nodes.r.data();
  const double* xz = nodes.z.data();
  const double* vr = nodes.vr.data();
  const double* vz = nodes.vz.data();
  double dt_min = std::numeric_limits<double>::max();
  double internal = 0;
  const bool failure = params.failure;
  const bool any_dormant = s.dormant.any();
  for (int e = 0; e < ne; ++e) {
    if (!elems.alive[e]) continue;
    if (any_dormant && s.dormant.asleep(elems.part[e])) {
      s.skipped_element_cycles += 1;
      continue;
    }
    s.element_cycles += 1;
    const auto& nd = elems.nodes[e];
    const PartModel& model = params.models[elems.part[e]];
    double r[4], z[4], rh[4], zh[4], ur[4], uz[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = xr[nd[i]];
      z[i] = xz[nd[i]];
      ur[i] = vr[nd[i]];
      uz[i] = vz[nd[i]];
      rh[i] = r[i] - 0.5 * dt * ur[i];
      zh[i] = z[i] - 0.5 * dt * uz[i];
    }
    const QuadGeometry gh = quad_geometry(rh, zh);
    const QuadGeometry gn = quad_geometry(r, z);
    if (!(gn.area > 0.0 && gn.volume > 0.0) || !quad_is_convex(r, z)) {
      if (failure) {
        // A folded element cannot be integrated: it leaves the mesh as a particle with the state
        // it had (issue 6: conversion rather than a crash), counted apart from real failures.
        failed.add(e, FailureMode::none, ConversionCause::folded);
        internal += elems.energy[e];
        continue;
      }
      return {0.0, "element " + std::to_string(e) + " of part '" + params.part_names[elems.part[e]] +
                       "' inverted (a corner folded)" +
                       printf_string(" at r = %.3f mm, z = %.3f mm", 250.0 * (r[0] + r[1] + r[2] + r[3]),
                                     250.0 * (z[0] + z[1] + z[2] + z[3]))};
    }
    const RateOfDeformation d = rate_of_deformation(gh, ur, uz);
    if (failure && -d.trace * dt > kCrushPerStep) {
      // Crushed by a large fraction of its volume in one step: no longer a continuum element
      // (its viscosity would explode); it converts like a folded one (issue 6).
      failed.add(e, FailureMode::none, ConversionCause::crushed);
      internal += elems.energy[e];
      continue;
    }
    const double v_old = elems.volume[e], v_new = gn.volume, v0 = elems.volume0[e];
    const double dv = v_new - v_old;
    const double rho = elems.mass[e] / v_new;
    const double mu = v0 / v_new - 1.0;
    if (mu > model.eos.max_compression())
      return {0.0, "element " + std::to_string(e) + " compressed beyond the equation of state's range" +
                       printf_string(" (mu = %.3f)", mu)};
    const double length = quad_length(r, z, gn.area);
    const double q = bulk_viscosity(params.viscosity, rho, length, elems.sound_speed[e], d.trace);

    // The viscosity's work on the step's volume change is that of the forces it gave: the nodal
    // forces of step n carry q(n-1/2), those of step n+1 the new q(n+1/2), so the work over the
    // volume change dV(n+1/2) is their mean (the compatible energy of Caramana, Shashkov & Whalen,
    // J. Comput. Phys. 146, 227, 1998). Charging the new q alone heated every compressing element
    // by (q_new - q_old) dV / 2 more than its forces did work: +2.4% of the energy in 0.4 us of a
    // 12 km/s impact, 1.3% with the mean (0.08% at half the step; docs/solver.md).
    const double q_work = 0.5 * (elems.viscosity[e] + q);
    DeviatoricState st = deviatoric_state_of(elems, e);
    const MaterialPointUpdate mp =
        update_material_point(model, st, d, dt, rho, mu, elems.energy[e], elems.pressure[e], q_work, dv, gh.volume, v0);
    const PressureUpdate& pu = mp.eos;
    if (!std::isfinite(pu.pressure) || !std::isfinite(st.s_rr) || !std::isfinite(st.s_rz))
      return {0.0, "non-finite stress in element " + std::to_string(e)};
    store_deviatoric_state(elems, e, st);
    elems.pressure[e] = pu.pressure;
    elems.energy[e] = pu.energy;
    elems.viscosity[e] = q;
    elems.volume[e] = v_new;
    internal += pu.energy;

    if (failure) {
      // Cockcroft–Latham damage of this step (failure.hpp); the criteria read it after the update,
      // averaged over the material length (failure_check.hpp).
      elems.damage[e] += cockcroft_latham_damage_step(model, st, pu.pressure, mp.plastic_strain_increment);
    }

    const double k = eos_bulk_stiffness(model.eos, mu, pu.energy / v0, pu.pressure);
    const double c = sound_speed(model, k, rho);
    if (!(c > 0.0 && std::isfinite(c))) {
      // No wave speed: the EOS tangent went negative (the Steinberg fit is past the maximum of A(mu),
      // which only a crushed element reaches; issue 6 stability case tiny_elements_contact_20_km_s).
      // A NaN speed would poison the next step's hourglass force, viscosity and time step, so the
      // element converts like a crushed one, or the run stops.
      if (failure) {
        failed.add(e, FailureMode::none, ConversionCause::no_sound_speed);
        continue;
      }
      return {0.0, "element " + std::to_string(e) + " has no real sound speed" + printf_string(" (mu = %.3f)", mu) +
                       ": outside the equation of state's range"};
    }
    elems.sound_speed[e] = c;
    const double dt_e = element_time_step(params.viscosity, length, c, d.trace);
    if (failure && dt_e < params.erosion_dt) {
      // An element crushed so far that its own step would stall the run leaves the mesh as a
      // particle (LS-DYNA's TSMIN erosion; issue 6), counted with the distortion conversions.
      failed.add(e, FailureMode::none, ConversionCause::small_step);
      continue;
    }
    dt_min = std::min(dt_min, dt_e);
  }
  // Kinetic energy is known at n+1/2, internal energy at n+1: the ledger pairs it with the
  // mean of the internal energies at n and n+1 (otherwise a phase error of dt/2 times the power).
  s.tally.internal = 0.5 * (s.tally.internal_end_of_step + internal);
  s.tally.internal_end_of_step = internal;
  return {dt_min, {}};
}

}  // namespace hvi
