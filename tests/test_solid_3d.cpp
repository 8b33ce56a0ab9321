// The 3D formulation in motion (issue 15): an elastic wave and flyer plates against their closed
// forms, a Taylor bar, a sphere on a plate and a hypervelocity impact as quarter models against the
// axisymmetric solver on the same cells, conservation (a spinning block, an elastic impact, an
// oblique impact), threads, the outcome of constructed shield states, and the fields and section
// pictures a 3D run writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "measurements_3d.hpp"
#include "outcome.hpp"
#include "paraview_support.hpp"
#include "run_output_3d.hpp"
#include "scene_3d.hpp"
#include "scene_io.hpp"
#include "simulation.hpp"
#include "simulation_3d.hpp"
#include "test_support.hpp"

using namespace hvi;

namespace {

PartSpec aluminium(const std::string& name, EosKind eos, StrengthKind strength) {
  PartSpec p;
  p.name = name;
  p.material_name = "aa6061-t6";
  p.material = test::aa6061();
  p.eos = eos;
  p.strength = strength;
  return p;
}

int nearest_node(const NodeStore3& nodes, double x, double y, double z) {
  int best = 0;
  double best_d = 1e300;
  for (int n = 0; n < nodes.size(); ++n) {
    const double d = std::hypot(nodes.x[n] - x, nodes.y[n] - y, nodes.z[n] - z);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

}  // namespace

// A laterally confined elastic column (uniaxial strain) moving at -V stops against a rigid wall
// at z = 0: the wave runs up at c_L = sqrt((K + 4G/3)/rho) and leaves the column at rest under
// sigma_zz = -rho c_L V. Timing between two stations removes the start-up; 2% as in 2D.
TEST(Solid3D, ConfinedColumnWaveSpeedAndStress) {
  Scene3 scene;
  scene.name = "column-3d";
  scene.parts = {aluminium("column", EosKind::linear, StrengthKind::elastic)};
  const double v = 20.0;
  scene.velocity = {{0.0, 0.0, -v}};
  add_box(scene.mesh, {{0, 0, 0}, {0.5e-3, 0.5e-3, 50e-3}, {2, 2, 200}}, 0);
  scene.constraints.push_back({2, 0.0, kFixZ});  // the wall
  scene.end_time = 7e-6;
  Simulation3 sim(scene);
  for (auto& c : sim.state().nodes.constraint) c |= kFixX | kFixY;  // confined: every node
  const int lower = nearest_node(sim.state().nodes, 0, 0, 10e-3), upper = nearest_node(sim.state().nodes, 0, 0, 35e-3);
  std::vector<double> t, v_lower, v_upper;
  sim.begin();
  while (sim.step()) {
    t.push_back(sim.state().t);
    v_lower.push_back(sim.state().nodes.vz[lower]);
    v_upper.push_back(sim.state().nodes.vz[upper]);
  }
  const RunResult3 r = sim.finish();
  ASSERT_TRUE(r.ok) << r.error;
  const Material m = test::aa6061();
  const double c_l = std::sqrt((m.bulk_modulus() + 4.0 / 3.0 * m.shear_modulus()) / m.density);
  const double t1 = test::crossing_time(t, v_lower, -0.5 * v), t2 = test::crossing_time(t, v_upper, -0.5 * v);
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, t1);
  const double measured = 25e-3 / (t2 - t1);
  // the stress behind the front, in the elements between the wall and 8 mm
  const HexElementStore& e = sim.state().elems;
  double szz = 0;
  int count = 0;
  for (int k = 0; k < e.size(); ++k) {
    double zc = 0;
    for (int n : e.nodes[k]) zc += sim.state().nodes.z[n] / 8;
    if (zc > 8e-3) continue;
    szz += e.s_zz[k] - e.pressure[k];
    ++count;
  }
  szz /= count;
  const double sigma = -m.density * c_l * v;
  std::printf(
      "3D column: wave speed %.1f m/s (closed form %.1f, %.3f%%), sigma_zz %.3f MPa (%.3f MPa, %.2f%%), "
      "energy error %.2e, %ld steps, %.3f us per element cycle\n",
      measured, c_l, 100 * (measured / c_l - 1), szz / 1e6, sigma / 1e6, 100 * (szz / sigma - 1), r.energy_error,
      r.steps, r.us_per_element_cycle);
  EXPECT_NEAR(measured, c_l, 0.02 * c_l);
  EXPECT_NEAR(szz, sigma, 0.02 * std::abs(sigma));
  EXPECT_NEAR(v_lower.back(), 0.0, 0.05 * v);
}

// Taylor impact of an AA6061-T6 bar (R = 4 mm, L = 20 mm, 250 m/s) on a rigid frictionless wall:
// the quarter model (symmetry planes x = 0 and y = 0, the wall v_z = 0 at z = 0) against the
// axisymmetric solver with cells of the same size (0.5 mm). Final length within 2% (the two
// integrate the same continuum; the 3D section is a 32-sided polygon, 0.6% less area), the
// foot's radius within 5%.
TEST(Solid3D, TaylorBarQuarterModelMatchesTheAxisymmetricBar) {
  const double R = 4e-3, L = 20e-3, V = 250.0, end = 40e-6;
  // axisymmetric
  Scene s2 = test::blocks_scene("taylor-2d", end * 1e6);
  auto bar = test::block("bar", 0, R * 1e3, 0, L * 1e3, 8, 40, EosKind::mie_gruneisen, StrengthKind::mjc);
  bar.velocity_z = -V;
  s2.parts = {bar};
  s2.solver.failure = false;
  Simulation sim2(s2, {});
  NodeStore& n2 = sim2.state().nodes;
  for (int n = 0; n < n2.size(); ++n)
    if (n2.z[n] == 0.0) {
      n2.constraint[n] |= kFixAxial;
      n2.vz[n] = 0.0;
    }
  const RunResult r2 = sim2.run();
  ASSERT_EQ(r2.status, RunStatus::ok) << r2.error;
  double length2 = 0, foot2 = 0;
  for (int n = 0; n < n2.size(); ++n) {
    length2 = std::max(length2, n2.z[n]);
    if (std::abs(n2.z[n]) < 1e-9) foot2 = std::max(foot2, n2.r[n]);
  }
  // 3D quarter model
  Scene3 s3;
  s3.name = "taylor-3d";
  s3.parts = {aluminium("bar", EosKind::mie_gruneisen, StrengthKind::mjc)};
  s3.velocity = {{0, 0, -V}};
  add_quarter_cylinder(s3.mesh, {R, 0.0, L, 4, 40}, 0);
  s3.constraints = {{0, 0.0, kFixX}, {1, 0.0, kFixY}, {2, 0.0, kFixZ}};
  s3.end_time = end;
  s3.solver.failure = false;  // as the 2D bar
  Simulation3 sim3(s3);
  const RunResult3 r3 = sim3.run();
  ASSERT_TRUE(r3.ok) << r3.error;
  const NodeStore3& n3 = sim3.state().nodes;
  double length3 = 0, foot3 = 0;
  for (int n = 0; n < n3.size(); ++n) {
    length3 = std::max(length3, n3.z[n]);
    if (std::abs(n3.z[n]) < 1e-9) foot3 = std::max(foot3, std::hypot(n3.x[n], n3.y[n]));
  }
  std::printf(
      "Taylor bar: final length %.3f mm (axisymmetric %.3f, %+.2f%%), foot radius %.3f mm (%.3f, %+.2f%%); "
      "3D energy error %.2e (2D %.2e), hourglass %.2f%% of the initial energy (2D %.2f%%), %d hexes, %ld steps, "
      "%.2f s, %.3f us per element cycle (2D %.3f)\n",
      length3 * 1e3, length2 * 1e3, 100 * (length3 / length2 - 1), foot3 * 1e3, foot2 * 1e3, 100 * (foot3 / foot2 - 1),
      r3.energy_error, r2.energy_error, 100 * r3.hourglass_energy / r3.initial_energy,
      100 * r2.final_energy.hourglass / r2.initial_energy.total(), sim3.state().elems.size(), r3.steps, r3.wall_s,
      r3.us_per_element_cycle, r2.us_per_element_cycle);
  EXPECT_LT(length2, 0.95 * L);  // it did deform plastically
  EXPECT_NEAR(length3, length2, 0.02 * length2);
  EXPECT_NEAR(foot3, foot2, 0.05 * foot2);
  EXPECT_LT(r3.energy_error, 1e-2);
}

// A free elastic block spinning about a skew axis and translating: no force acts, so momentum is
// kept to round-off, the energy within 0.5%, and a rigid rotation makes no stress (the objective
// rate): the largest von Mises stress stays below 1% of what the same angle of rotation would
// give as a strain, G * theta.
TEST(Solid3D, SpinningBlockKeepsMomentumEnergyAndMakesNoStress) {
  Scene3 scene;
  scene.name = "spinning-block";
  scene.parts = {aluminium("block", EosKind::linear, StrengthKind::elastic)};
  scene.velocity = {{10.0, -5.0, 3.0}};
  add_box(scene.mesh, {{-2e-3, -2e-3, -2e-3}, {2e-3, 2e-3, 2e-3}, {6, 6, 6}}, 0);
  scene.end_time = 20e-6;
  Simulation3 sim(scene);
  // omega about (1, 2, 2)/3 at 2000 rad/s: rim speed 5.7 m/s, 0.04 rad in the run
  const double w[3] = {2000.0 / 3, 4000.0 / 3, 4000.0 / 3};
  NodeStore3& nodes = sim.state().nodes;
  for (int n = 0; n < nodes.size(); ++n) {
    nodes.vx[n] += w[1] * nodes.z[n] - w[2] * nodes.y[n];
    nodes.vy[n] += w[2] * nodes.x[n] - w[0] * nodes.z[n];
    nodes.vz[n] += w[0] * nodes.y[n] - w[1] * nodes.x[n];
  }
  const RunResult3 r = sim.run();
  ASSERT_TRUE(r.ok) << r.error;
  const HexElementStore& e = sim.state().elems;
  double vm_max = 0;
  for (int k = 0; k < e.size(); ++k) vm_max = std::max(vm_max, von_mises(deviatoric_state_of(e, k)));
  const double theta = 2000.0 * scene.end_time, g_theta = test::aa6061().shear_modulus() * theta;
  double dp = 0, p = 0;
  for (int k = 0; k < 3; ++k) {
    dp = std::max(dp, std::abs(r.momentum[k] - r.momentum0[k]));
    p = std::max(p, std::abs(r.momentum0[k]));
  }
  std::printf(
      "spinning block: energy error %.2e, momentum change %.2e of %.2e, largest von Mises %.3f MPa "
      "(G theta %.1f MPa), %ld steps\n",
      r.energy_error, dp, p, vm_max / 1e6, g_theta / 1e6, r.steps);
  EXPECT_LT(r.energy_error, 5e-3);
  EXPECT_LT(dp, 1e-12 * p);
  EXPECT_LT(vm_max, 0.01 * g_theta);
}

// Symmetric Al-on-Al flyer plate in uniaxial strain through the 3D contact: the plateau pressure
// is the Hugoniot's rho0 (c0 + s u_p) u_p with u_p = V/2, within 3% as in 2D, at 2 and 6.7 km/s
// (the contact must be stiff enough to carry a 90 GPa shock).
namespace {
void check_flyer_plate_3d(double impact_speed, double end_us, double depth_min_mm, double depth_max_mm) {
  Scene3 scene;
  scene.name = "flyer-plate-3d";
  scene.parts = {aluminium("flyer", EosKind::mie_gruneisen, StrengthKind::mjc),
                 aluminium("target", EosKind::mie_gruneisen, StrengthKind::mjc)};
  scene.velocity = {{0, 0, -impact_speed}, {0, 0, 0}};
  add_box(scene.mesh, {{0, 0, 0}, {0.5e-3, 0.5e-3, 4e-3}, {2, 2, 32}}, 0);
  add_box(scene.mesh, {{0, 0, -12e-3}, {0.5e-3, 0.5e-3, -0.005e-3}, {2, 2, 96}}, 1);
  scene.end_time = end_us * 1e-6;
  scene.solver.failure = false;  // the shocked state, not spall, as in 2D
  Simulation3 sim(scene);
  for (auto& c : sim.state().nodes.constraint) c |= kFixX | kFixY;  // confined: uniaxial strain
  for (int n = 0; n < sim.state().nodes.size(); ++n) sim.state().nodes.vx[n] = sim.state().nodes.vy[n] = 0;
  const RunResult3 r = sim.run();
  ASSERT_TRUE(r.ok) << r.error;
  const HexElementStore& e = sim.state().elems;
  const NodeStore3& n = sim.state().nodes;
  double p = 0, up = 0;
  int count = 0;
  for (int k = 0; k < e.size(); ++k) {
    if (e.part[k] != 1) continue;
    double zc = 0, vz = 0;
    for (int i : e.nodes[k]) {
      zc += n.z[i] / 8;
      vz += n.vz[i] / 8;
    }
    if (zc < -depth_max_mm * 1e-3 || zc > -depth_min_mm * 1e-3) continue;
    p += e.pressure[k];
    up += -vz;
    ++count;
  }
  ASSERT_GT(count, 10);
  p /= count;
  up /= count;
  const double u = 0.5 * impact_speed, hugoniot = 2700.0 * (5240.0 + 1.40 * u) * u;
  std::printf(
      "3D flyer plate at %.0f m/s: plateau %.3f GPa, Hugoniot %.3f GPa (%+.2f%%), u_p %.1f m/s (%+.2f%%), "
      "energy error %.2e, contact energy %.2e of %.2e J, %ld steps\n",
      impact_speed, p / 1e9, hugoniot / 1e9, 100 * (p / hugoniot - 1), up, 100 * (up / u - 1), r.energy_error,
      r.contact_energy, r.initial_energy, r.steps);
  EXPECT_NEAR(p, hugoniot, 0.03 * hugoniot);
  EXPECT_NEAR(up, u, 0.02 * u);
  EXPECT_LT(r.energy_error, 0.01);
}
}  // namespace

TEST(Solid3D, FlyerPlateHugoniotPressureThroughContact) { check_flyer_plate_3d(2000.0, 1.0, 1.5, 4.0); }
TEST(Solid3D, HypervelocityFlyerPlateHugoniotPressureThroughContact) { check_flyer_plate_3d(6700.0, 0.6, 1.0, 3.0); }

// Two elastic blocks collide and separate, as a quarter model (symmetry planes x = 0, y = 0):
// total energy (kinetic + internal + hourglass + contact) within 0.5%, axial momentum to
// round-off (the planes only take x and y reactions), as the 2D test asks.
TEST(Solid3D, ElasticImpactConservesEnergyAndAxialMomentum) {
  Scene3 scene;
  scene.name = "elastic-impact-3d";
  scene.parts = {aluminium("flyer", EosKind::linear, StrengthKind::elastic),
                 aluminium("target", EosKind::linear, StrengthKind::elastic)};
  scene.velocity = {{0, 0, -50.0}, {0, 0, 0}};
  add_box(scene.mesh, {{0, 0, 0}, {1.5e-3, 1.5e-3, 3e-3}, {6, 6, 12}}, 0);
  add_box(scene.mesh, {{0, 0, -6e-3}, {2.5e-3, 2.5e-3, -0.02e-3}, {10, 10, 24}}, 1);
  scene.constraints = {{0, 0.0, kFixX}, {1, 0.0, kFixY}};
  scene.end_time = 6e-6;
  Simulation3 sim(scene);
  const RunResult3 r = sim.run();
  ASSERT_TRUE(r.ok) << r.error;
  double flyer_pz = 0;
  const NodeStore3& n = sim.state().nodes;
  for (int i = 0; i < n.size(); ++i)
    if (n.part[i] == 0) flyer_pz += n.mass[i] * n.vz[i];
  std::printf(
      "3D elastic impact: energy error %.3e, axial momentum change %.3e of %.3e, flyer keeps %.1f%% of its "
      "momentum, %ld steps, %.3f us per element cycle\n",
      r.energy_error, std::abs(r.momentum[2] - r.momentum0[2]), std::abs(r.momentum0[2]),
      100 * flyer_pz / r.momentum0[2], r.steps, r.us_per_element_cycle);
  const EnergyTally3& t = sim.state().tally;
  std::printf("  end: kinetic %.4e, internal %.4e, hourglass %.4e, contact %.4e J; start %.4e J\n", t.kinetic,
              t.internal, t.hourglass_work, t.contact_work, r.initial_energy);
  EXPECT_LT(r.energy_error, 5e-3);
  EXPECT_LT(std::abs(r.momentum[2] - r.momentum0[2]), 1e-11 * std::abs(r.momentum0[2]));
  EXPECT_LT(flyer_pz / r.momentum0[2], 0.5);  // the collision really happened
}

// The scene's own sphere and plate in 3D (scene_3d: cube-sphere, graded butterfly plate, quarter
// model, held rim) against the axisymmetric run of the same scene and cells: a 3 mm sphere at
// 0.3 km/s on a 4 mm plate, elastoplastic (no failure), 3 us after contact. The crater depth on
// the axis within 5% (the sphere's 3D facets and the 2D butterfly differ at the contact point),
// the share of the projectile's momentum the plate took within 3% of the 2D share (each of its own
// sphere's: the 3D facets hold 1.2% less volume), and the 3D ledger within 1%.
TEST(Solid3D, SphereOnPlateQuarterModelMatchesTheAxisymmetricRun) {
  Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/sphere_on_plate.json",
                           {"projectile.diameter_mm=3", "projectile.velocity_km_s=0.3", "target.radius_mm=8",
                            "time.end_us=3", "time.snapshots_us=[]", "output.hdf5=false", "solver.failure=false"});
  Simulation sim2(scene, {});
  const RunResult r2 = sim2.run();
  ASSERT_EQ(r2.status, RunStatus::ok) << r2.error;
  const NodeStore& n2 = sim2.state().nodes;
  double depth2 = 0, plate_pz2 = 0;
  for (int n = 0; n < n2.size(); ++n) {
    if (n2.part[n] != 1) continue;
    if (n2.r[n] == 0.0) depth2 = std::max(depth2, -n2.z[n] * (n2.z[n] > -1e-3));
    plate_pz2 += n2.mass[n] * n2.vz[n];
  }
  const double share2 = plate_pz2 / sim2.state().parts[0].impulse.initial;
  Simulation3 sim3(scene_3d(scene));
  const RunResult3 r3 = sim3.run();
  ASSERT_TRUE(r3.ok) << r3.error;
  const NodeStore3& n3 = sim3.state().nodes;
  double depth3 = 0, plate_pz3 = 0;
  for (int n = 0; n < n3.size(); ++n) {
    if (n3.part[n] != 1) continue;
    if (n3.x[n] == 0.0 && n3.y[n] == 0.0) depth3 = std::max(depth3, -n3.z[n] * (n3.z[n] > -1e-3));
    plate_pz3 += n3.mass[n] * n3.vz[n];
  }
  const double share3 = plate_pz3 / r3.momentum0[2];
  std::printf(
      "sphere on plate: crater depth on the axis %.4f mm (axisymmetric %.4f, %+.2f%%), the plate took %.2f%% "
      "of the projectile's momentum (%.2f%%, %+.2f%%); 3D %d hexes, %ld steps, %.1f s, %.3f us per element "
      "cycle, energy error %.2e (2D %.2e)\n",
      depth3 * 1e3, depth2 * 1e3, 100 * (depth3 / depth2 - 1), 100 * share3, 100 * share2, 100 * (share3 / share2 - 1),
      sim3.state().elems.size(), r3.steps, r3.wall_s, r3.us_per_element_cycle, r3.energy_error, r2.energy_error);
  EXPECT_GT(depth2, 0.05e-3);  // a real crater
  EXPECT_NEAR(depth3, depth2, 0.05 * depth2);
  EXPECT_NEAR(share3, share2, 0.03 * share2);
  EXPECT_LT(r3.energy_error, 0.01);
}

// A hypervelocity normal impact with failure and DES particles, as a quarter model against the
// axisymmetric run on the same cells: Piekutowski's 4-1283 (9.53 mm sphere at 6.72 km/s on a
// 0.968 mm plate) at 0.5 mm, measured at tau3 = 20.4 us. Issue 15's targets: the residual
// velocity within 1 percentage point, the hole diameter within 5%.
TEST(Solid3D, HypervelocityImpactQuarterModelMatchesTheAxisymmetricRun) {
  // DES debris on both paths (the 3D formulation has DES spheres only; the axisymmetric default
  // is SPH).
  Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/piekutowski/4-1283.json",
                           {"projectile.gap_mm=0.05", "mesh.size_mm=0.5", "time.snapshots_us=[]", "output.hdf5=false",
                            "solver.particle_kind=des"});
  const RunResult r2 = run(scene);
  ASSERT_EQ(r2.status, RunStatus::ok) << r2.error;
  Simulation3 sim3(scene_3d(scene));
  const RunResult3 r3 = sim3.run();
  ASSERT_TRUE(r3.ok) << r3.error;
  const Measurements3 m3 = measure_3d(scene, sim3.state(), 0, 1, {0, 0, scene.parts[0].velocity_z});
  ASSERT_TRUE(r2.measurements.residual_velocity_pct && r2.measurements.com_velocity_pct &&
              r2.measurements.hole_diameter_mm && r2.measurements.converted_pct);
  const double v2 = *r2.measurements.residual_velocity_pct, com2 = *r2.measurements.com_velocity_pct,
               hole2 = *r2.measurements.hole_diameter_mm, converted2 = *r2.measurements.converted_pct;
  std::printf(
      "4-1283 at 0.5 mm: residual velocity %.2f%% (axisymmetric %.2f%%), centre of mass %.2f%% (%.2f%%), hole "
      "%.2f mm (%.2f mm, %+.1f%%), converted %.1f%% (%.1f%%); 3D %d hexes, %d particles, %ld steps, %.1f s "
      "(2D %.1f s, %ld steps), energy error %.2e (2D %.2e), %.3f us per element cycle\n",
      m3.residual_velocity_pct, v2, m3.com_velocity_pct, com2, m3.hole_diameter_mm, hole2,
      100 * (m3.hole_diameter_mm / hole2 - 1), m3.converted_pct, converted2, sim3.state().elems.size(), r3.particles,
      r3.steps, r3.wall_s, r2.wall_s, r2.steps, r3.energy_error, r2.energy_error, r3.us_per_element_cycle);
  std::printf("  3D steps limited by the elements %ld, solid contact %ld, particle contact %ld\n",
              r3.step_tally.limited_by[0], r3.step_tally.limited_by[1], r3.step_tally.limited_by[2]);
  EXPECT_NEAR(m3.residual_velocity_pct, v2, 1.0);
  EXPECT_NEAR(m3.hole_diameter_mm, hole2, 0.05 * hole2);
  // The debris cloud's front disc, by the same definition (measurements.hpp cloud_front): within
  // 15% of the axisymmetric run's, well inside the 25% SPEC §4 allows against the radiograph (the
  // particles differ: spheres here, rings there).
  ASSERT_TRUE(r2.measurements.cloud_diameter_mm && m3.cloud_diameter_mm && m3.front_velocity_pct);
  std::printf("  cloud diameter %.2f mm (axisymmetric %.2f mm, %+.1f%%), front velocity %.2f%% (%.2f%%)\n",
              *m3.cloud_diameter_mm, *r2.measurements.cloud_diameter_mm,
              100 * (*m3.cloud_diameter_mm / *r2.measurements.cloud_diameter_mm - 1), *m3.front_velocity_pct,
              r2.measurements.front_velocity_pct.value_or(NAN));
  EXPECT_NEAR(*m3.cloud_diameter_mm, *r2.measurements.cloud_diameter_mm, 0.15 * *r2.measurements.cloud_diameter_mm);
  // The momentum budget closes: the projectile's change is its contact impulses to round-off (it is
  // free of any support), the plate's up to its held rim's reaction.
  const std::vector<PartMomentumBudget> budget = momentum_budget_3d(scene, sim3.state(), 4.0);
  ASSERT_EQ(budget.size(), 2u);
  const double p0 = std::abs(budget[0].initial);
  std::printf("  momentum budget: projectile %.4f -> %.4f N s (unaccounted %.1e), target impulse %.4f N s\n",
              budget[0].initial, budget[0].final, budget[0].unaccounted(),
              budget[1].solid_contact + budget[1].particle_face + budget[1].particle_particle);
  EXPECT_NEAR(budget[0].initial, 4.0 * r3.momentum0[2], 1e-12 * p0);  // all the momentum is the projectile's
  EXPECT_LT(std::abs(budget[0].unaccounted()), 1e-9 * p0);
  EXPECT_LT(std::abs(budget[1].unaccounted()), 1e-2 * p0);
}

// The element loops on two threads give the same run, to the bit, as on one (every sum is reduced
// in element order: state_3d.hpp); the figures printed are the speed-up on this machine.
TEST(Solid3D, TwoThreadsGiveTheSameRunToTheBit) {
  Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/sphere_on_plate.json",
                           {"projectile.diameter_mm=3", "projectile.velocity_km_s=0.3", "target.radius_mm=8",
                            "time.end_us=1.5", "time.snapshots_us=[]", "output.hdf5=false", "solver.failure=false"});
  const Scene3 s3 = scene_3d(scene);
  Simulation3 one(s3, 1), two(s3, 2);
  const RunResult3 r1 = one.run(), r2 = two.run();
  ASSERT_TRUE(r1.ok && r2.ok);
  std::printf(
      "3D sphere on plate, %d hexes, %ld steps: 1 thread %.2f s (%.3f us per element cycle), 2 threads %.2f s: "
      "speed-up %.2f\n",
      one.state().elems.size(), r1.steps, r1.wall_s, r1.us_per_element_cycle, r2.wall_s, r1.wall_s / r2.wall_s);
  EXPECT_EQ(r1.steps, r2.steps);
  EXPECT_EQ(r1.final_energy, r2.final_energy);
  const NodeStore3& a = one.state().nodes;
  const NodeStore3& b = two.state().nodes;
  int differ = 0;
  for (int n = 0; n < a.size(); ++n) differ += a.x[n] != b.x[n] || a.y[n] != b.y[n] || a.z[n] != b.z[n];
  EXPECT_EQ(differ, 0);
}

// An oblique impact as a half model (symmetry plane y = 0), run through the solver's entry point
// like any scene: a 3 mm sphere at 2 km/s and 45 degrees on a 2 mm plate, with failure and
// particles, 2 us. No constraint acts along x (the held rim fixes z only), so the x momentum of
// all material, nodes and particles, is conserved to round-off; the ledger within 1%.
TEST(Solid3D, ObliqueImpactHalfModelConservesTangentialMomentum) {
  Scene scene = load_scene(
      std::string(HVI_SOURCE_DIR) + "/configs/scenes/sphere_on_plate.json",
      {"formulation=auto", "projectile.obliquity_deg=45", "projectile.diameter_mm=3", "projectile.velocity_km_s=2",
       "target.thickness_mm=2", "target.radius_mm=6", "time.end_us=2", "time.snapshots_us=[]", "output.hdf5=false"});
  ASSERT_EQ(scene.formulation, Formulation::three_d);
  Simulation3 sim(scene_3d(scene));
  const RunResult3 r = sim.run();
  ASSERT_TRUE(r.ok) << r.error;
  std::printf(
      "oblique 45 deg: x momentum %.6e -> %.6e (%.1e relative), energy error %.2e, %d particles, %ld steps, "
      "%.1f s\n",
      r.momentum0[0], r.momentum[0], std::abs(r.momentum[0] / r.momentum0[0] - 1), r.energy_error, r.particles, r.steps,
      r.wall_s);
  EXPECT_NEAR(r.momentum0[0] / r.momentum0[2], -1.0, 1e-12);  // the velocity at 45 degrees
  EXPECT_GT(r.momentum0[0], 0.0);
  EXPECT_NEAR(r.momentum[0], r.momentum0[0], 1e-11 * r.momentum0[0]);
  EXPECT_LT(r.energy_error, 0.01);
  EXPECT_GT(r.particles, 0);  // it failed and converted
}

// SPEC §5 on a 3D state (outcome.hpp's criteria through its 3D view): a Whipple shield as a
// quarter model, judged as built (no failure), with a 3 mm hole cut through the rear wall on the
// axis (a perforation: a through-hole of at least classify.min_hole_diameter), and with a
// projectile particle placed beyond the intact rear face (nothing came through a hole: not a
// perforation) — the constructed states of tests/test_outcome.cpp in 3D.
TEST(Solid3D, OutcomeOfConstructedWhippleStates) {
  Scene scene =
      load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json",
                 {"formulation=3d", "projectile.diameter_mm=2", "mesh.size_mm=0.5", "bumper.radius_mm=8",
                  "rear_wall.radius_mm=8", "rear_wall.standoff_mm=10", "output.hdf5=false", "time.snapshots_us=[]"});
  const int wall = 2;
  ASSERT_EQ(scene.parts[wall].name, "rear_wall");
  {
    Simulation3 sim(scene_3d(scene));
    OutcomeMonitor monitor(scene, sim.state(), full_body_factor_3d(scene));
    EXPECT_FALSE(monitor.check(sim.state(), 0.0));
    EXPECT_EQ(monitor.outcome(), Outcome::no_failure);
  }
  {
    Simulation3 sim(scene_3d(scene));
    State3& s = sim.state();
    for (int e = 0; e < s.elems.size(); ++e) {
      if (s.elems.part[e] != wall) continue;
      double x = 0, y = 0;
      for (int n : s.elems.nodes[e]) {
        x += s.nodes.x[n] / 8;
        y += s.nodes.y[n] / 8;
      }
      if (std::hypot(x, y) < 1.5e-3) s.elems.alive[e] = 0;
    }
    OutcomeMonitor monitor(scene, s, full_body_factor_3d(scene));
    EXPECT_EQ(monitor.check(s, 0.0), StopReason::perforation);
    ASSERT_EQ(monitor.outcome(), Outcome::perforation);
    const auto ev = monitor.evidence();
    ASSERT_TRUE(ev);
    std::printf("3D hole: %s, diameter %.2f mm\n", ev->criterion.c_str(), ev->hole_diameter_mm);
    EXPECT_EQ(ev->criterion, "hole through the wall's thickness");
    EXPECT_GE(ev->hole_diameter_mm, 2.5);
    EXPECT_LE(ev->hole_diameter_mm, 3.5);
  }
  {
    Simulation3 sim(scene_3d(scene));
    State3& s = sim.state();
    const double rear = scene.parts[wall].front_z - scene.parts[wall].thickness;
    ParticleStore3& P = s.particles;
    for (auto* v : {&P.x, &P.y, &P.vx, &P.vy, &P.fx, &P.fy, &P.fz, &P.energy}) v->push_back(0.0);
    P.z.push_back(rear - 2e-3);
    P.vz.push_back(-3000.0);
    P.mass.push_back(1e-6);
    P.radius.push_back(0.25e-3);
    P.temperature.push_back(293);
    P.part.push_back(0);
    P.element.push_back(0);
    P.mode.push_back(FailureMode::cockcroft_latham);
    OutcomeMonitor monitor(scene, s, full_body_factor_3d(scene));
    EXPECT_FALSE(monitor.check(s, 0.0));  // the wall still reaches the axis: no opening, no perforation
    EXPECT_EQ(monitor.outcome(), Outcome::no_failure);
  }
}

namespace {

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

// Issue 15, item 5: a 3D run (the oblique half model, failing and converting) writes run.h5 /
// run.xdmf of hexahedra and spheres, which ParaView's readers open with every element, node and
// particle, and a section picture per snapshot cut through the plane of symmetry y = 0 (a half
// model: both sides of x = 0 already, so not mirrored).
TEST(Solid3D, FieldsAndSectionOfA3DRunOpenInParaView) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hvi_fields_3d_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/sphere_on_plate.json",
                           {"formulation=auto", "projectile.obliquity_deg=45", "projectile.diameter_mm=3",
                            "projectile.velocity_km_s=2", "target.thickness_mm=2", "target.radius_mm=6",
                            "time.end_us=2", "time.snapshots_us=[0,2]", "output.hdf5=true", "output.pictures=true"});
  RunOptions options;
  options.output_dir = dir.string();
  const RunResult r = run(scene, options);
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  ASSERT_GT(r.particles, 0);
  EXPECT_EQ(fs::path(r.hdf5_path), dir / "run.h5");
  ASSERT_TRUE(fs::exists(dir / "run.xdmf"));
  EXPECT_GE(r.history.size(), 2u);
  std::vector<fs::path> pictures;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".svg") pictures.push_back(entry.path());
  ASSERT_EQ(pictures.size(), 2u);
  for (const fs::path& picture : pictures) {
    const std::string svg = file_text(picture);
    EXPECT_NE(svg.find("<polygon"), std::string::npos) << picture;
    EXPECT_EQ(svg.find("<use"), std::string::npos) << picture << ": a half model is not mirrored";
    EXPECT_NE(svg.find("in the plane y = 0"), std::string::npos) << picture;
  }
  if (!have_tool("pvpython")) {
    fs::remove_all(dir);
    GTEST_SKIP() << "pvpython (ParaView) not installed: the files were written, not read back";
  }
  std::ofstream(dir / "check.py") << pvpython_prelude << R"(
path, elements, nodes, particles = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
for make in (pv.Xdmf3ReaderS, pv.XDMFReader):
    name = make.__name__
    reader = make(FileNames=[path]) if make is pv.XDMFReader else make(FileName=[path])
    times = list(reader.TimestepValues)
    assert len(times) == 2, (name, times)
    reader.UpdatePipeline(times[-1])
    blocks = list(leaves(sm.Fetch(reader)))
    mesh = [b for b in blocks if b.GetNumberOfCells() == elements and b.GetNumberOfPoints() == nodes]
    assert mesh, (name, [(b.GetNumberOfPoints(), b.GetNumberOfCells()) for b in blocks])
    mesh = mesh[0]
    assert all(mesh.GetCellType(i) == 12 for i in range(elements)), name  # VTK_HEXAHEDRON
    lo_x, hi_x, lo_y, hi_y, lo_z, hi_z = mesh.GetBounds()
    assert lo_x < 0 < hi_x and lo_y == 0 < hi_y, (name, mesh.GetBounds())  # the half y >= 0
    assert mesh.GetPointData().GetArray('velocity').GetNumberOfComponents() == 3, name
    assert mesh.GetCellData().GetArray('pressure_pa') is not None, name
    spheres = [b for b in blocks if b.GetNumberOfPoints() == particles and b.GetNumberOfCells() == particles]
    assert spheres and spheres[0].GetPointData().GetArray('radius') is not None, (name, particles)
print('ok')
)";
  const std::string command = "pvpython --force-offscreen-rendering " + (dir / "check.py").string() + " " +
                              (dir / "run.xdmf").string() + " " + std::to_string(r.elements) + " " +
                              std::to_string(r.nodes) + " " + std::to_string(r.particles) + " > " +
                              (dir / "pv.txt").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << file_text(dir / "pv.txt");
  fs::remove_all(dir);
}
