// Tier 1: the pieces of mesh-objective fracture (issue 12) at a material point and on a mesh —
// the non-local window's weights and means (nonlocal_average.hpp), the equation of state's tension
// cutoff at the spall strength, and the shock heating of the temperature (material_point.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "equation_of_state.hpp"
#include "failure.hpp"
#include "failure_check.hpp"
#include "material_point.hpp"
#include "nonlocal_average.hpp"
#include "part_model.hpp"
#include "scene_io.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

using namespace hvi;

namespace {

constexpr double mm = 1e-3;

Scene plate_scene(double h_mm) {
  return load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/monolithic.json",
                    {"mesh.size_mm=" + std::to_string(h_mm), "projectile.velocity_km_s=0.001", "output.pictures=false",
                     "output.hdf5=false"});
}

int part_of(const Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (scene.parts[i].name == name) return static_cast<int>(i);
  return -1;
}

struct Centroid {
  double r, z;
};
Centroid centroid(const State& s, int e) {
  Centroid c{0, 0};
  for (int n : s.elems.nodes[e]) {
    c.r += 0.25 * s.nodes.r[n];
    c.z += 0.25 * s.nodes.z[n];
  }
  return c;
}

// An element of the plate's fine zone well inside it (away from the axis, the faces and the
// graded zone), nearest to (r, z below the front face).
int interior_element(const Scene& scene, const State& s, double r, double depth) {
  const int plate = part_of(scene, "target");
  const double z = scene.parts[plate].front_z - depth;
  int best = -1;
  double best_d = 1e30;
  for (int e = 0; e < s.elems.size(); ++e) {
    if (s.elems.part[e] != plate) continue;
    const Centroid c = centroid(s, e);
    const double d = std::hypot(c.r - r, c.z - z);
    if (d < best_d) best_d = d, best = e;
  }
  return best;
}

}  // namespace

// The window covers the area of one element of the material length l whatever the mesh: a unit
// spike on an interior element alone averages to that element's share of the window, its area
// h_r h_z / l^2 (itself, half of each face neighbour, a quarter of each corner one at h = l/2); a
// mesh as coarse as l stays (nearly) local: the plate's rows are 4.4 mm / lround(4.4 mm / h)
// thick, a little under 0.25 mm, so its neighbours overlap the window by about 1%.
TEST(NonlocalAverage, WindowCoversTheMaterialLengthOnEveryMesh) {
  const double l = 0.25 * mm;
  for (const double h : {0.5, 0.25, 0.125, 0.0625}) {
    const Scene scene = plate_scene(h);
    const Simulation sim(scene, {});
    const State& s = sim.state();
    const NonlocalAverage average(s, std::vector<double>(scene.parts.size(), l));
    const int e = interior_element(scene, s, 2.0 * mm, 2.2 * mm);
    std::vector<double> spike(s.elems.size(), 0.0);
    spike[e] = 1.0;
    const double own = average.averages(e) ? average.mean(spike, e) : 1.0;
    if (h >= 0.25) {
      EXPECT_GT(own, 0.95) << "h = " << h;
      continue;
    }
    const int side = static_cast<int>(std::lround(l / (h * mm)));
    EXPECT_EQ(average.neighbour_count(e), (side + 1) * (side + 1)) << "h = " << h;
    double r0 = 1e30, r1 = -1e30, z0 = 1e30, z1 = -1e30;
    for (int n : s.elems.nodes[e]) {
      r0 = std::min(r0, s.nodes.r[n]), r1 = std::max(r1, s.nodes.r[n]);
      z0 = std::min(z0, s.nodes.z[n]), z1 = std::max(z1, s.nodes.z[n]);
    }
    EXPECT_NEAR(own, (r1 - r0) * (z1 - z0) / (l * l), 1e-9) << "h = " << h;
    // A field linear in r and z is its own mean at the centroid (the window is symmetric), up to
    // the ring volumes' growth with r, which shifts the mean radius by Var(r)/r < (l/2)^2 / r.
    std::vector<double> linear(s.elems.size());
    for (int k = 0; k < s.elems.size(); ++k) {
      const Centroid c = centroid(s, k);
      linear[k] = 1.0 + 100.0 * c.z + 40.0 * c.r;
    }
    const Centroid c = centroid(s, e);
    EXPECT_NEAR(average.mean(linear, e), 1.0 + 100.0 * c.z + 40.0 * c.r, 40.0 * l * l / (4.0 * c.r)) << "h = " << h;
  }
}

// The tension cutoff: a Mie–Grüneisen point stretched past its spall strength carries exactly
// -spall_strength, and the energy update stays the trapezoidal p dV work with that pressure.
TEST(SpallStrength, TensionIsCutOffAtTheSpallStrength) {
  const Scene scene = plate_scene(0.5);
  const PartModel model = part_models(scene).front();
  ASSERT_NEAR(model.eos.tension_limit, 1.2e9, 1.0);  // AA6061-T6 (configs/materials)
  const double v0 = 1e-9;
  for (const double mu : {-0.001, -0.01, -0.05}) {
    const double dv = v0 / (1.0 + mu) - v0, e_star = 0.0;
    const PressureUpdate u = update_pressure(model.eos, mu, e_star, dv, v0);
    const double uncapped = eos_pressure(model.eos, mu, u.energy / v0);
    if (uncapped > -1.2e9) {
      EXPECT_NEAR(u.pressure, uncapped, 1e-6 * 1.2e9) << "mu = " << mu;
    } else {
      EXPECT_DOUBLE_EQ(u.pressure, -1.2e9) << "mu = " << mu;
    }
    EXPECT_DOUBLE_EQ(u.energy, e_star - 0.5 * u.pressure * dv) << "mu = " << mu;
  }
  // -0.001 is elastic tension (rho0 c0^2 mu = -74 MPa); -0.05 would be -3.7 GPa uncapped.
  EXPECT_DOUBLE_EQ(update_pressure(model.eos, -0.05, 0.0, v0 / 0.95 - v0, v0).pressure, -1.2e9);
}

// Isentropic compression (no viscosity, no plastic work) of a Mie–Grüneisen point with a = 0:
// Gamma = Gamma0 V/V0, so d ln T = -Gamma0 dV/V0 and T = T0 exp(Gamma0 (V0 - V)/V0); released
// back to V0 it returns to T0 (reversible).
TEST(ShockHeating, IsentropeOfTheGruneisenTemperatureEquation) {
  const Scene scene = plate_scene(0.5);
  PartModel model = part_models(scene).front();
  model.eos.a = 0.0;
  const double v0 = 1.0, t0 = 293.0;
  const int steps = 2000;
  double t = t0, v = v0;
  auto step_to = [&](double v_next) {
    const double mu = v0 / v_next - 1.0;
    t = shock_heated_temperature(model, t, mu, 0.0, v_next - v, model.eos.rho0 * v0 / v_next, v0);
    v = v_next;
  };
  for (int i = 1; i <= steps; ++i) step_to(v0 * (1.0 - 0.2 * i / steps));
  const double expected = t0 * std::exp(model.eos.gamma0 * 0.2);
  EXPECT_NEAR(t, expected, 1e-5 * expected);
  for (int i = steps - 1; i >= 0; --i) step_to(v0 * (1.0 - 0.2 * i / steps));
  EXPECT_NEAR(t, t0, 1e-6 * t0);
}

// The viscous work of a step is heat, m c_v dT = -q dV, which the step's compression heats further
// as it enters: one step must equal the same volume change in 1000 steps with the same q (the
// solution of the linear temperature equation for a constant source), and the heat it adds lies
// between -q dV / (m c_v) and that times the isentrope's factor.
TEST(ShockHeating, ViscousWorkBecomesHeat) {
  const Scene scene = plate_scene(0.5);
  const PartModel model = part_models(scene).front();
  const double v0 = 1e-9, dv = -1.5e-10, q = 2e9;  // per radian volumes, Pa: 15% in one step
  const double v_new = v0 + dv, mu = v0 / v_new - 1.0, rho = model.eos.rho0 * v0 / v_new;
  const double isentropic = shock_heated_temperature(model, 293.0, mu, 0.0, dv, rho, v0);
  const double heated = shock_heated_temperature(model, 293.0, mu, q, dv, rho, v0);
  double t = 293.0, v = v0;
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) {
    const double v_next = v + dv / steps;
    t = shock_heated_temperature(model, t, v0 / v_next - 1.0, q, dv / steps, model.eos.rho0 * v0 / v_next, v0);
    v = v_next;
  }
  // Within 1% of the heat: the one step evaluates Gamma / V at the step's middle (a second-order
  // error, 0.6% here); adding the heat uncompressed, as before, was 14% short.
  EXPECT_NEAR(heated, t, 1e-2 * (t - isentropic));
  const double heat = -q * dv / (rho * v_new * model.specific_heat);
  EXPECT_GT(heated - isentropic, heat);
  EXPECT_LT(heated - isentropic, heat * isentropic / 293.0);
  // Expansion is never heated by the viscosity (q acts in compression only).
  EXPECT_NEAR(shock_heated_temperature(model, 293.0, v0 / (v0 - dv) - 1.0, q, -dv, rho, v0),
              shock_heated_temperature(model, 293.0, v0 / (v0 - dv) - 1.0, 0.0, -dv, rho, v0), 1e-12);
}

// The critical temperature follows the melt line: Tc at rest, 3.5 Tc at the 6.7 km/s Hugoniot
// compression (eta = 1.5 at 90 GPa; the shock's 3150-3250 K is just past it, so only the
// strongest shocks melt in the shock, weaker ones on release), rising monotonically with
// compression; without a Grüneisen EOS it stays Tc.
TEST(CriticalTemperature, FollowsTheMeltLineWithCompression) {
  const double tc = 804.0, gamma0 = 1.97, a = 0.48;
  EXPECT_DOUBLE_EQ(critical_temperature_at(tc, 1.0, gamma0, a), tc);
  const double at_hugoniot = critical_temperature_at(tc, 1.5, gamma0, a);
  EXPECT_NEAR(at_hugoniot / tc, std::exp(2.0 * a / 3.0) * std::pow(1.5, 2.0 * (gamma0 - a - 1.0 / 3.0)), 1e-12);
  EXPECT_NEAR(at_hugoniot / tc, 3.52, 0.01);
  double previous = 0;
  for (double eta = 0.9; eta <= 2.0; eta += 0.05) {
    const double t = critical_temperature_at(tc, eta, gamma0, a);
    EXPECT_GT(t, previous) << "eta = " << eta;
    previous = t;
  }
  EXPECT_DOUBLE_EQ(critical_temperature_at(tc, 1.5, 0.0, a), tc);
}

// solver.molten_conversion: an element past its critical temperature becomes particles at once
// ("at_criterion", SPEC §1 as written), or only once its pressure has released ("released", the
// default with DES rings, which carry no pressure: docs/solver.md "Molten elements convert once
// released"); with SPH particles, which carry it on, the default is SPEC §1's.
TEST(MoltenConversion, MoltenElementsUnderPressureWaitForTheRelease) {
  Scene scene = test::blocks_scene("molten", 1.0);
  scene.parts = {test::block("block", 0, 0.75, 0, 0.25, 3, 1, EosKind::mie_gruneisen, StrengthKind::mjc)};
  Simulation sim(scene, {});
  State& s = sim.state();
  ASSERT_GE(s.elems.size(), 3);
  const std::vector<PartModel> models = part_models(scene);
  const double pressures[3] = {1e9, 0.0, -1e8};
  for (int e = 0; e < s.elems.size(); ++e) {
    s.elems.temperature[e] = e < 3 ? 2000.0 : 293.0;  // 2000 K: past Tc = 804 K at rest
    s.elems.pressure[e] = e < 3 ? pressures[e] : 0.0;
  }
  auto listed = [&](bool once_released) {
    FailedElements failed;
    FailureCheck(s, models, once_released).run(s, failed);
    std::vector<int> out;
    for (const FailedElements::Entry& entry : failed.entries()) {
      EXPECT_EQ(entry.mode, FailureMode::temperature);
      out.push_back(entry.element);
    }
    return out;
  };
  EXPECT_EQ(listed(false), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(listed(true), (std::vector<int>{1, 2}));

  const std::string file = std::string(HVI_SOURCE_DIR) + "/configs/scenes/monolithic.json";
  // SPH debris is the axisymmetric default (docs/results/default_particle_kind.md) and converts at
  // the criterion; DES rings wait for the release.
  EXPECT_EQ(load_scene(file, {}).solver.particle_kind, ParticleKind::sph);
  EXPECT_EQ(load_scene(file, {}).solver.molten_conversion, MoltenConversion::at_criterion);
  EXPECT_EQ(load_scene(file, {"solver.particle_kind=des"}).solver.molten_conversion, MoltenConversion::released);
  EXPECT_EQ(
      load_scene(file, {"solver.particle_kind=des", "solver.molten_conversion=at_criterion"}).solver.molten_conversion,
      MoltenConversion::at_criterion);
  EXPECT_EQ(
      load_scene(file, {"solver.particle_kind=sph", "solver.molten_conversion=released"}).solver.molten_conversion,
      MoltenConversion::released);
}
