#include "element_update_3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "failure.hpp"
#include "hexahedron.hpp"
#include "material_point.hpp"
#include "printf_string.hpp"
#include "sound_speed.hpp"

namespace hvi {

ElementUpdate update_hexes(State3& s, const ElementUpdateParams& params, double dt, FailedElements& failed) {
  const NodeStore3& nodes = s.nodes;
  HexElementStore& elems = s.elems;
  const int ne = elems.size();
  // Per element: the energy it adds to the tally and its stable step; a listed element's cause.
  // Reduced below in element order, so the sums and the conversion list are those of a serial loop.
  s.element_energy.assign(ne, 0.0);
  s.element_dt.assign(ne, std::numeric_limits<double>::max());
  std::vector<std::int8_t> cause(ne, -1);  // ConversionCause of a listed element
  std::vector<std::uint8_t> counted(ne, 0);  // adds its energy to the tally
  int error_element = ne;
  std::string error;
  auto stop = [&](int e, std::string why) {
#pragma omp critical(hvi_hex_update_error)
    if (e < error_element) {
      error_element = e;
      error = std::move(why);
    }
  };
  auto list = [&](int e, ConversionCause why, double energy) {
    cause[e] = static_cast<std::int8_t>(why);
    counted[e] = 1;
    s.element_energy[e] = energy;
  };
  const bool any_dormant = s.dormant.any();
  std::vector<std::uint8_t> asleep(ne, 0);
  // Chunks of 64 dealt in turn: the parts lie in element order, and a dormant or eroded part in one
  // thread's contiguous half would leave that thread idle (the result does not depend on it).
  // Eight blocks per thread, dealt in turn: contiguous enough for the node gathers to stay in
  // cache, and balanced when a part (in element order) is dormant or eroded (state_3d.hpp: the
  // result does not depend on the split).
  const int chunk = std::max(64, ne / (8 * s.threads));
#pragma omp parallel for schedule(static, chunk) num_threads(s.threads) if (s.threads > 1)
  for (int e = 0; e < ne; ++e) {
    if (!elems.alive[e]) continue;
    if (any_dormant && s.dormant.asleep(elems.part[e])) {  // at rest, unstressed: nothing changes
      asleep[e] = 1;
      continue;
    }
    const auto& nd = elems.nodes[e];
    const PartModel& model = params.models[elems.part[e]];
    double x[8], y[8], z[8], xh[8], yh[8], zh[8], vx[8], vy[8], vz[8];
    hex_positions(nodes, nd, x, y, z);
    for (int i = 0; i < 8; ++i) {
      vx[i] = nodes.vx[nd[i]];
      vy[i] = nodes.vy[nd[i]];
      vz[i] = nodes.vz[nd[i]];
      xh[i] = x[i] - 0.5 * dt * vx[i];
      yh[i] = y[i] - 0.5 * dt * vy[i];
      zh[i] = z[i] - 0.5 * dt * vz[i];
    }
    const HexGeometry gh = hex_geometry(xh, yh, zh);
    const HexGeometry gn = hex_geometry(x, y, z);
    const bool failure = params.failure;
    if (!(gn.volume > 0.0) || !hex_corners_positive(x, y, z)) {
      if (failure) {  // leaves the mesh as a particle with the state it had, as in 2D
        list(e, ConversionCause::folded, elems.energy[e]);
        continue;
      }
      stop(e, "element " + std::to_string(e) + " of part '" + params.part_names[elems.part[e]] +
                  "' inverted (a corner folded)");
      continue;
    }
    const RateOfDeformation3 d = hex_rate_of_deformation(gh, vx, vy, vz);
    if (failure && -d.trace * dt > kCrushPerStep) {
      list(e, ConversionCause::crushed, elems.energy[e]);
      continue;
    }
    const double v_old = elems.volume[e], v_new = gn.volume, v0 = elems.volume0[e];
    const double dv = v_new - v_old;
    const double rho = elems.mass[e] / v_new;
    const double mu = v0 / v_new - 1.0;
    if (mu > model.eos.max_compression()) {
      stop(e, "element " + std::to_string(e) + " compressed beyond the equation of state's range" +
                  printf_string(" (mu = %.3f)", mu));
      continue;
    }
    const double length = hex_length(x, y, z, gn.volume);
    const double q = bulk_viscosity(params.viscosity, rho, length, elems.sound_speed[e], d.trace);
    const double q_work = 0.5 * (elems.viscosity[e] + q);  // the compatible viscous work, as in 2D
    DeviatoricState3 st = deviatoric_state_of(elems, e);
    const MaterialPointUpdate mp =
        update_material_point(model, st, d, dt, rho, mu, elems.energy[e], elems.pressure[e], q_work, dv, gh.volume, v0);
    const PressureUpdate& pu = mp.eos;
    if (!std::isfinite(pu.pressure) || !std::isfinite(st.s_xx) || !std::isfinite(st.s_xy)) {
      stop(e, "non-finite stress in element " + std::to_string(e));
      continue;
    }
    store_deviatoric_state(elems, e, st);
    elems.pressure[e] = pu.pressure;
    elems.energy[e] = pu.energy;
    elems.viscosity[e] = q;
    elems.volume[e] = v_new;
    counted[e] = 1;
    s.element_energy[e] = pu.energy;
    // the step's Cockcroft–Latham damage (failure.hpp); the criteria read it after the update
    if (failure) elems.damage[e] += cockcroft_latham_damage_step(model, st, pu.pressure, mp.plastic_strain_increment);
    const double k = eos_bulk_stiffness(model.eos, mu, pu.energy / v0, pu.pressure);
    const double c = sound_speed(model, k, rho);
    if (!(c > 0.0 && std::isfinite(c))) {
      if (failure) {
        list(e, ConversionCause::no_sound_speed, pu.energy);
        continue;
      }
      stop(e, "element " + std::to_string(e) + " has no real sound speed" + printf_string(" (mu = %.3f)", mu));
      continue;
    }
    elems.sound_speed[e] = c;
    const double dt_e = element_time_step(params.viscosity, length, c, d.trace);
    if (failure && dt_e < params.erosion_dt) {
      list(e, ConversionCause::small_step, pu.energy);
      continue;
    }
    s.element_dt[e] = dt_e;
  }
  if (error_element < ne) return {0.0, error};
  double dt_min = std::numeric_limits<double>::max();
  double internal = 0;
  for (int e = 0; e < ne; ++e) {
    if (elems.alive[e]) (asleep[e] ? s.skipped_element_cycles : s.element_cycles) += 1;
    if (counted[e]) internal += s.element_energy[e];
    if (cause[e] >= 0) failed.add(e, FailureMode::none, static_cast<ConversionCause>(cause[e]));
    dt_min = std::min(dt_min, s.element_dt[e]);
  }
  s.tally.internal = 0.5 * (s.tally.internal_end_of_step + internal);
  s.tally.internal_end_of_step = internal;
  return {dt_min, {}};
}

double initial_hex_time_step(const State3& s, const ViscosityParams& viscosity) {
  double dt_min = std::numeric_limits<double>::max();
  for (int e = 0; e < s.elems.size(); ++e) {
    double x[8], y[8], z[8];
    hex_positions(s.nodes, s.elems.nodes[e], x, y, z);
    const HexGeometry g = hex_geometry(x, y, z);
    dt_min = std::min(dt_min, element_time_step(viscosity, hex_length(x, y, z, g.volume), s.elems.sound_speed[e], 0.0));
  }
  return dt_min;
}

}  // namespace hvi
