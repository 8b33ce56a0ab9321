// Tier 1 (analytic) and tier 2 (conservation) checks of the explicit axisymmetric solver in motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "equation_of_state.hpp"
#include "part_model.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

using namespace hvi;
using test::block;

namespace {

int nearest_node(const NodeStore& nodes, double r, double z) {
  int best = 0;
  double best_d = 1e300;
  for (int n = 0; n < nodes.size(); ++n) {
    const double d = std::hypot(nodes.r[n] - r, nodes.z[n] - z);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

double longitudinal_wave_speed(const Material& m) {
  return std::sqrt((m.bulk_modulus() + 4.0 / 3.0 * m.shear_modulus()) / m.density);
}

}  // namespace

// A laterally confined column (v_r = 0 everywhere: uniaxial strain) struck by an elastic flyer: the
// longitudinal wave runs at c_L = sqrt((K + 4G/3)/rho). Timing between two stations removes the
// contact's own delay. Tolerance 2% (issue #2).
TEST(Verification, ConfinedColumnWaveSpeed) {
  Scene scene = test::blocks_scene("column-wave", 7.0);
  auto flyer = block("flyer", 0, 0.5, 0.0, 5.0, 2, 20, EosKind::linear, StrengthKind::elastic);
  flyer.velocity_z = -20.0;
  flyer.confine_radial = true;
  auto column = block("column", 0, 0.5, -50.0, -0.01, 2, 200, EosKind::linear, StrengthKind::elastic);
  column.confine_radial = true;
  scene.parts = {flyer, column};

  Simulation sim(scene, {});
  const int upper = nearest_node(sim.state().nodes, 0.0, -10e-3), lower = nearest_node(sim.state().nodes, 0.0, -35e-3);
  std::vector<double> t, v_upper, v_lower;
  sim.begin();
  while (sim.step()) {
    t.push_back(sim.state().t);
    v_upper.push_back(-sim.state().nodes.vz[upper]);
    v_lower.push_back(-sim.state().nodes.vz[lower]);
  }
  const RunResult r = sim.finish();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  const double up = 10.0;  // symmetric elastic impact: half the flyer speed
  const double t1 = test::crossing_time(t, v_upper, 0.5 * up), t2 = test::crossing_time(t, v_lower, 0.5 * up);
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, t1);
  const double c_l = longitudinal_wave_speed(test::aa6061());
  const double measured = 25e-3 / (t2 - t1);
  std::printf("wave speed %.1f m/s, closed form %.1f m/s, error %.3f%%\n", measured, c_l, 100 * (measured / c_l - 1));
  EXPECT_NEAR(measured, c_l, 0.02 * c_l);
  // and the particle velocity behind the front is half the flyer speed (elastic, equal impedances)
  EXPECT_NEAR(v_lower.back(), up, 0.05 * up);
}

// Symmetric Al-on-Al flyer plate in uniaxial strain: the shocked state has u_p = V/2 and the
// plateau pressure is the Hugoniot's rho0 (c0 + s u_p) u_p (issue #2: within 3% at 2 km/s). The
// same at 6.7 km/s (Piekutowski's speed, ~90 GPa) checks that the penalty contact is stiff enough
// to carry a hypervelocity shock: a soft contact caps the pressure far below the Hugoniot.
namespace {
// Temperature on the Mie–Grüneisen Hugoniot (issue 12's shock heating): along it the energy is
// e_H = p_H (v0 - v) / 2, and c_v dT = de_H + p_H dv - c_v Gamma T dv / v (T ds = de + p dv, with
// (dp/dT)_v = Gamma c_v / v). Integrated in mu from the unshocked state (RK2, 20000 steps) to the
// compression whose pressure is p; p_H = A / (1 - B mu / (2 (1 + mu))) from P = A + B E_v.
double hugoniot_temperature(const EosModel& eos, double cv, double t0, double p_target) {
  const double v0 = 1.0 / eos.rho0;
  auto p_h = [&](double mu) {
    const EosCoefficients c = eos_coefficients(eos, mu);
    return c.A / (1.0 - c.B * mu / (2.0 * (1.0 + mu)));
  };
  auto v_of = [&](double mu) { return v0 / (1.0 + mu); };
  auto e_h = [&](double mu) { return 0.5 * p_h(mu) * (v0 - v_of(mu)); };
  auto slope = [&](double mu, double t, double dmu) {  // dT over [mu, mu + dmu] at temperature t
    const double dv = v_of(mu + dmu) - v_of(mu), vm = 0.5 * (v_of(mu + dmu) + v_of(mu));
    const double pm = 0.5 * (p_h(mu) + p_h(mu + dmu));
    return (e_h(mu + dmu) - e_h(mu) + pm * dv) / cv - eos_gruneisen(eos, mu + 0.5 * dmu) * t * dv / vm;
  };
  double mu = 0, t = t0;
  const int steps = 20000;
  double mu_end = 0;
  while (p_h(mu_end) < p_target) mu_end += 1e-4;
  const double dmu = mu_end / steps;
  for (int i = 0; i < steps; ++i, mu += dmu) {
    const double k1 = slope(mu, t, dmu);
    t += 0.5 * (k1 + slope(mu, t + k1, dmu));
  }
  return t;
}

//
// cells_r sets the width (0.25 mm cells): uniaxial strain makes the answer width-independent, so a
// wide plate (40 cells, 10 mm) must give the narrow column's plateau. Averaged over r < 4 mm.
void check_flyer_plate(double impact_speed, double end_us, double depth_min_mm, double depth_max_mm, int cells_r = 2) {
  Scene scene = test::blocks_scene("flyer-plate", end_us);
  const double width_mm = 0.25 * cells_r;
  auto flyer = block("flyer", 0, width_mm, 0.0, 4.0, cells_r, 32, EosKind::mie_gruneisen, StrengthKind::mjc);
  flyer.velocity_z = -impact_speed;
  flyer.confine_radial = true;
  auto target = block("target", 0, width_mm, -12.0, -0.005, cells_r, 96, EosKind::mie_gruneisen, StrengthKind::mjc);
  target.confine_radial = true;
  scene.parts = {flyer, target};
  scene.solver.failure = false;  // the shocked state, not spall: no conversion in a 1D column

  Simulation sim(scene, {});
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  // Average the pressure of target elements between the two depths below the target's impact face
  // where it is now: behind the shock front and ahead of the release from the flyer's rear face at
  // the end time. Measured from the moving face, not from z = 0: at 6.7 km/s the face has moved
  // 2 mm by 0.6 us, and a window fixed in space took in the elements at the face, whose extra
  // entropy is the viscosity's wall heating at the impact plane (Noh 1987), not the Hugoniot state;
  // it grows as the step shrinks (printed below, not judged).
  const ElementStore& e = sim.state().elems;
  const NodeStore& n = sim.state().nodes;
  double face_z = -std::numeric_limits<double>::max();
  for (int i = 0; i < n.size(); ++i)
    if (n.part[i] == 1) face_z = std::max(face_z, n.z[i]);
  double face_temperature = 0;  // the hottest target element within 0.2 mm of the face
  double sum = 0, particle_velocity = 0, temperature = 0;
  int count = 0;
  for (int k = 0; k < e.size(); ++k) {
    if (e.part[k] != 1) continue;
    double rc = 0, zc = 0, vz = 0;
    for (int i : e.nodes[k]) {
      rc += 0.25 * n.r[i];
      zc += 0.25 * n.z[i];
      vz += 0.25 * n.vz[i];
    }
    if (zc > face_z - 0.2e-3) face_temperature = std::max(face_temperature, e.temperature[k]);
    if (rc > 4e-3 || zc < face_z - depth_max_mm * 1e-3 || zc > face_z - depth_min_mm * 1e-3) continue;
    sum += e.pressure[k];
    temperature += e.temperature[k];
    particle_velocity += -vz;
    ++count;
  }
  ASSERT_GT(count, 10);
  const double p = sum / count, up_measured = particle_velocity / count;
  const double up = 0.5 * impact_speed, hugoniot = 2700.0 * (5240.0 + 1.40 * up) * up;
  std::printf("V %.0f m/s, %d radial cells: plateau pressure %.3f GPa, Hugoniot %.3f GPa (%.2f%%), u_p %.1f m/s\n",
              impact_speed, cells_r, p / 1e9, hugoniot / 1e9, 100 * (p / hugoniot - 1), up_measured);
  EXPECT_NEAR(p, hugoniot, 0.03 * hugoniot);
  EXPECT_NEAR(up_measured, up, 0.02 * up);
  // The shocked temperature: the bulk viscosity's work is the shock's entropy (material_point.hpp),
  // plus the plastic work the Hugoniot of a fluid leaves out (a few K at these pressures).
  const PartModel model = part_models(scene)[1];
  const double t_h = hugoniot_temperature(model.eos, model.specific_heat, 293.0, hugoniot);
  const double t_measured = temperature / count;
  std::printf(
      "V %.0f m/s: plateau temperature %.0f K, Hugoniot temperature %.0f K (%.2f%%); at the impact face %.0f K\n",
      impact_speed, t_measured, t_h, 100 * (t_measured / t_h - 1), face_temperature);
  EXPECT_NEAR(t_measured, t_h, 0.05 * (t_h - 293.0));
}
}  // namespace

TEST(Verification, FlyerPlateHugoniotPressure) { check_flyer_plate(2000.0, 1.0, 1.5, 4.0); }

// At 6.7 km/s: Us = 9.9 km/s and u_p = 3.35 km/s, so at 0.6 us the shock is 5.9 mm below the
// target's original face and 3.9 mm below the face where it is now (the window 1.0-3.0 mm below it
// is shocked, and the compressed flyer's release has not reached it yet).
TEST(Verification, HypervelocityFlyerPlateHugoniotPressure) { check_flyer_plate(6700.0, 0.6, 1.0, 3.0); }

// The same shots 10 mm wide (40 radial cells instead of 2). Two width dependences of the penalty
// contact made these fail: at 2 km/s the spring restarted whenever a node on a vertex flipped
// between the two faces meeting there (plateau 11.6 GPa, -35%; penalty_contact.cpp), and at
// 6.7 km/s the closing-speed step limit used face lengths, twice the 0.125 mm depth the nodes close
// through under a wide plate's faces (longer first steps, deeper contact, the run stopped on an
// inverted element).
TEST(Verification, WideFlyerPlateHugoniotPressure) { check_flyer_plate(2000.0, 1.0, 1.5, 4.0, 40); }
TEST(Verification, WideHypervelocityFlyerPlateHugoniotPressure) { check_flyer_plate(6700.0, 0.6, 1.0, 3.0, 40); }

// Two elastic cylinders collide and separate: total energy (kinetic + internal + hourglass +
// contact) is conserved within 0.5%, axial momentum to round-off (issue #2).
TEST(Verification, ElasticImpactConservesEnergyAndMomentum) {
  Scene scene = test::blocks_scene("elastic-impact", 6.0);
  auto flyer = block("flyer", 0, 3.0, 0.0, 3.0, 12, 12, EosKind::linear, StrengthKind::elastic);
  flyer.velocity_z = -50.0;
  auto target = block("target", 0, 5.0, -6.0, -0.02, 20, 24, EosKind::linear, StrengthKind::elastic);
  scene.parts = {flyer, target};
  Simulation sim(scene, {});
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  std::printf("energy error %.3e, momentum error %.3e, steps %ld, contact energy at end %.3e J of %.3e J\n",
              r.energy_error, r.momentum_error, r.steps, r.final_energy.contact, r.initial_energy.total());
  EXPECT_LT(r.energy_error, 5e-3);
  EXPECT_LT(r.momentum_error, 1e-11);
  // The collision really happened: the flyer lost most of its momentum to the target.
  EXPECT_LT(r.final_energy.kinetic, 0.9 * r.initial_energy.kinetic);
}

// Breathing mode of a thin free ring (plane stress in the hoop direction): with only the hoop
// terms to restore it, r(t) oscillates at omega = sqrt(E/rho)/R. Period within 1%.
TEST(Verification, ThinRingBreathingModeChecksHoopTerms) {
  const double R = 50e-3;
  Scene scene = test::blocks_scene("ring", 130.0);
  auto ring = block("ring", 49.5, 50.5, 0.0, 1.0, 2, 2, EosKind::linear, StrengthKind::elastic);
  ring.velocity_r = 1.0;
  scene.parts = {ring};
  Simulation sim(scene, {});
  std::vector<double> t, v;
  sim.begin();
  while (sim.step()) {
    double mv = 0, m = 0;
    for (int k = 0; k < sim.state().nodes.size(); ++k) {
      mv += sim.state().nodes.mass[k] * sim.state().nodes.vr[k];
      m += sim.state().nodes.mass[k];
    }
    t.push_back(sim.state().t);
    v.push_back(mv / m);
  }
  const RunResult r = sim.finish();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  // Downward zero crossings of the mean radial velocity are one period apart.
  const std::vector<double> crossings = test::downward_zero_crossings(t, v);
  ASSERT_GE(crossings.size(), 2u);
  const double period = crossings[1] - crossings[0];
  const double expected = test::ring_breathing_period(R, test::aa6061());
  std::printf("ring period %.4f us, closed form %.4f us (%.3f%%), energy error %.2e\n", period * 1e6, expected * 1e6,
              100 * (period / expected - 1), r.energy_error);
  EXPECT_NEAR(period, expected, 0.01 * expected);
  EXPECT_LT(r.energy_error, 1e-3);
}
