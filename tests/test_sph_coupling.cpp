// SPH debris in the cycle (issue 13, second slice; docs/solver.md "SPH debris in the cycle"): a
// Piekutowski shot (4-1360, 0.465 mm plate at 6.62 km/s) on a coarse 0.5 mm mesh, 4 us after
// first contact, the plate free so that the whole run's axial momentum is conserved, run with
// solver.particle_kind "sph" and "des" on the same scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scene_io.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

using namespace hvi;

namespace {

struct Shot {
  RunResult result;
  double mass0 = 0, mass1 = 0;  // total mass (nodes + particles) at the start and the end
  int sph_particles = 0;
  double max_abs_pressure = 0;  // over the SPH particles at the end
  bool des_pair_force = false;  // a DES particle–particle contact force acted in some step
  int intact_sph = 0, intact_sph_stressed = 0;  // SPH particles not fractured; those with a deviator
  State final_state;
};

double total_mass(const State& s) {
  double m = 0;
  for (int n = 0; n < s.nodes.size(); ++n) m += s.nodes.mass[n];
  for (int i = 0; i < s.particles.size(); ++i) m += s.particles.mass[i];
  return m;
}

Scene shot_scene(const std::string& kind) {
  std::vector<std::string> sets = {"mesh.size_mm=0.5",  "time.end_us=4",         "time.snapshots_us=[]",
                                   "output.hdf5=false", "output.pictures=false", "target.fix_outer_edge=false"};
  if (!kind.empty()) sets.push_back("solver.particle_kind=" + kind);
  return load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/piekutowski/4-1360.json", sets);
}

Shot run_shot(const Scene& scene) {
  Shot shot;
  Simulation sim(scene, {});
  sim.begin();
  shot.mass0 = total_mass(sim.state());
  while (sim.step())
    for (double f : sim.state().particle_contact->pair_axial_force_by_part()) shot.des_pair_force |= f != 0.0;
  shot.result = sim.finish();
  const State& s = sim.state();
  shot.mass1 = total_mass(s);
  shot.sph_particles = s.sph.size();
  for (int i = 0; i < s.sph.size(); ++i) {
    shot.max_abs_pressure = std::max(shot.max_abs_pressure, std::abs(s.sph.pressure[i]));
    if (s.sph.fractured[i]) continue;
    ++shot.intact_sph;
    if (s.sph.s_rr[i] != 0.0 || s.sph.s_zz[i] != 0.0 || s.sph.s_rz[i] != 0.0) ++shot.intact_sph_stressed;
  }
  shot.final_state.nodes = s.nodes;
  shot.final_state.particles = s.particles;
  return shot;
}

const Shot& sph_shot() {
  static const Shot shot = run_shot(shot_scene("sph"));
  return shot;
}
const Shot& des_shot() {
  static const Shot shot = run_shot(shot_scene("des"));
  return shot;
}

double mass_error(const Shot& s) { return std::abs(s.mass1 - s.mass0) / s.mass0; }

// The largest part's unaccounted momentum (RunResult::momentum_budget), over the impact momentum.
double budget_error(const Shot& s) {
  double worst = 0, scale = 0;
  for (const auto& b : s.result.momentum_budget) scale = std::max(scale, std::abs(b.initial));
  for (const auto& b : s.result.momentum_budget) worst = std::max(worst, std::abs(b.unaccounted()));
  return worst / scale;
}

}  // namespace

TEST(SphCoupling, ConvertedElementsBecomeSphParticlesThatCarryPressure) {
  const Shot& s = sph_shot();
  ASSERT_EQ(s.result.status, RunStatus::ok) << s.result.error;
  std::printf("sph: %ld steps, %d particles, energy error %.3g, wall %.2f s\n", s.result.steps, s.result.particles,
              s.result.energy_error, s.result.wall_s);
  EXPECT_LT(s.result.energy_error, shot_scene("sph").solver.energy_error_limit);
  EXPECT_GT(s.result.converted_elements, 50);
  EXPECT_EQ(s.sph_particles, s.result.particles);  // index-aligned with the ParticleStore
  EXPECT_GT(s.max_abs_pressure, 1e6);  // they are a continuum, not rigid rings
  EXPECT_FALSE(s.des_pair_force);  // SPH pairs replace the DES springs
  // The DES run of the same scene has particle springs (what the SPH run replaced).
  EXPECT_TRUE(des_shot().des_pair_force);
  EXPECT_EQ(des_shot().sph_particles, 0);
}

// Conversion moves mass and momentum exactly in both kinds; the SPH pair forces are equal and
// opposite and the particle–face coupling is pairwise, so the sph run must be as tight as the des
// run. The figures are round-off (measured ~1e-16 mass, ~1e-15 momentum): "no worse than 2x des"
// is asserted above a floor of 1e-13, below which a ratio of round-off is noise.
TEST(SphCoupling, MassAndMomentumAsTightAsDes) {
  const Shot& s = sph_shot();
  const Shot& d = des_shot();
  ASSERT_EQ(s.result.status, RunStatus::ok) << s.result.error;
  ASSERT_EQ(d.result.status, RunStatus::ok) << d.result.error;
  std::printf("mass error: des %.3g, sph %.3g\n", mass_error(d), mass_error(s));
  std::printf("momentum error: des %.3g, sph %.3g\n", d.result.momentum_error, s.result.momentum_error);
  std::printf("momentum budget unaccounted: des %.3g, sph %.3g\n", budget_error(d), budget_error(s));
  std::printf("energy error: des %.3g, sph %.3g; wall: des %.2f s, sph %.2f s; steps: des %ld, sph %ld\n",
              d.result.energy_error, s.result.energy_error, d.result.wall_s, s.result.wall_s, d.result.steps,
              s.result.steps);
  constexpr double kRoundOff = 1e-13;
  EXPECT_LE(mass_error(s), std::max(2.0 * mass_error(d), kRoundOff));
  EXPECT_LE(s.result.momentum_error, std::max(2.0 * d.result.momentum_error, kRoundOff));
  EXPECT_LE(budget_error(s), std::max(2.0 * budget_error(d), kRoundOff));
}

// SPH is the axisymmetric default (docs/results/default_particle_kind.md): a scene that names no
// kind runs it to the bit (the same steps, ledger and final state); a 3D scene that names none gets
// DES spheres (test_config.cpp).
TEST(SphCoupling, SphIsTheDefaultBitForBit) {
  const Shot absent = run_shot(shot_scene(""));
  const Shot& sph = sph_shot();
  ASSERT_EQ(absent.result.status, RunStatus::ok) << absent.result.error;
  EXPECT_EQ(absent.result.steps, sph.result.steps);
  EXPECT_EQ(absent.result.final_dt, sph.result.final_dt);
  EXPECT_EQ(absent.result.final_energy.total(), sph.result.final_energy.total());
  EXPECT_EQ(absent.result.momentum_error, sph.result.momentum_error);
  EXPECT_EQ(absent.final_state.nodes.r, sph.final_state.nodes.r);
  EXPECT_EQ(absent.final_state.nodes.vz, sph.final_state.nodes.vz);
  EXPECT_EQ(absent.final_state.particles.z, sph.final_state.particles.z);
  EXPECT_EQ(absent.final_state.particles.vz, sph.final_state.particles.vz);
}

// A particle a distortion safeguard made did not fail: it keeps its element's strength and
// tension (sph_materials.hpp) until a criterion fractures it, and the run counts those
// (sph_fractured_later). On this shot two elements fold (their corners cross) and one of their
// particles fractures later; the intact ones must be exactly the rest, and carry a deviator.
TEST(SphCoupling, SafeguardParticlesKeepTheirStrengthUntilTheyFracture) {
  const Shot& sph = sph_shot();
  const int split = ConversionParams::from(shot_scene("sph").solver).split;
  std::printf("%d elements converted by a safeguard, %d of their particles fractured later, %d intact (%d stressed)\n",
              sph.result.converted_by_distortion, sph.result.sph_fractured_later, sph.intact_sph,
              sph.intact_sph_stressed);
  ASSERT_GT(sph.result.converted_by_distortion, 0);
  EXPECT_EQ(sph.intact_sph, split * split * sph.result.converted_by_distortion - sph.result.sph_fractured_later);
  EXPECT_EQ(sph.intact_sph_stressed, sph.intact_sph);
  EXPECT_EQ(des_shot().result.sph_fractured_later, 0);
}

namespace {

// The plateau of a symmetric AA6061 flyer-plate shot at 2 km/s in a wide disc (r < 10 mm): the
// mean pressure of the target elements at r < 4 mm between 1 and 3.5 mm deep at 0.75 us, behind
// the shock (front at ~5 mm) and ahead of the releases from the flyer's rear face (back at the
// interface at ~1.05 us) and from the discs' rim (at r = 4 mm after ~1 us). The flyer is SPH
// particles: its elements are converted before the run.
double sph_flyer_plateau_pressure(int& particles) {
  Scene scene = test::blocks_scene("fem-sph-interface", 0.75);
  auto flyer = test::block("flyer", 0, 10.0, 0.0, 4.0, 40, 32, EosKind::mie_gruneisen, StrengthKind::mjc);
  flyer.velocity_z = -2000.0;
  auto target = test::block("target", 0, 10.0, -8.0, -0.005, 40, 64, EosKind::mie_gruneisen, StrengthKind::mjc);
  scene.parts = {flyer, target};
  scene.solver.particle_kind = ParticleKind::sph;
  Simulation sim(scene, {});
  std::vector<int> flyer_elements;
  for (int e = 0; e < sim.state().elems.size(); ++e)
    if (sim.state().elems.part[e] == 0) flyer_elements.push_back(e);
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), flyer_elements);
  const RunResult r = sim.run();
  EXPECT_EQ(r.status, RunStatus::ok) << r.error;
  EXPECT_LT(r.energy_error, 0.01);
  EXPECT_LT(r.momentum_error, 1e-12);
  particles = r.particles;
  const ElementStore& e = sim.state().elems;
  const NodeStore& n = sim.state().nodes;
  double sum = 0;
  int count = 0;
  for (int k = 0; k < e.size(); ++k) {
    if (e.part[k] != 1) continue;
    double rc = 0, zc = 0;
    for (int i : e.nodes[k]) {
      rc += 0.25 * n.r[i];
      zc += 0.25 * n.z[i];
    }
    if (rc > 4e-3 || zc < -3.5e-3 || zc > -1e-3) continue;
    sum += e.pressure[k];
    ++count;
  }
  EXPECT_GT(count, 50);
  std::printf("energy error %.2e, momentum error %.2e, steps %ld\n", r.energy_error, r.momentum_error, r.steps);
  return count > 0 ? sum / count : 0.0;
}

}  // namespace

// A compression wave crossing the FEM/SPH interface (issue 13): the flyer is SPH particles, the
// target elements; they meet only through the particle–face contact. With equal materials the
// transmitted shock is the Hugoniot state at u_p = V/2, p_H = rho0 (c0 + s u_p) u_p = 17.93 GPa;
// whatever the interface reflects is missing from it. Bound: 5% (the all-element flyer plate in a
// confined column holds 3%, test_wave_verification; the SPH side here has no lateral confinement
// and its own discretisation). Measured: 17.38 GPa, -3.0%.
TEST(SphCoupling, ShockCrossesTheFemSphInterface) {
  const double up = 1000.0, hugoniot = 2700.0 * (5240.0 + 1.40 * up) * up;
  int particles = 0;
  const double p = sph_flyer_plateau_pressure(particles);
  std::printf("plateau behind the interface: %.3f GPa, Hugoniot %.3f GPa (%+.2f%%)\n", p / 1e9, hugoniot / 1e9,
              100 * (p / hugoniot - 1));
  // The flyer's 1280 particles; of the target's 2560 elements at most 1% converted (a fold at the
  // free rim, far from the measured region), none failed in the shocked state.
  EXPECT_GE(particles, 40 * 32);
  EXPECT_LE(particles, 40 * 32 + 26);
  EXPECT_NEAR(p, hugoniot, 0.05 * hugoniot);
}

// A particle released from a ~200 GPa shock must not expand past its fractured floor in one step
// (SphParams::max_volume_strain): the 14 km/s Whipple shot that the campaign met (3.6281 mm
// sphere, bumper at 0.25 mm) stopped on the energy guard at 0.18 us (5.5%) without the limit.
// Run through the bumper's first microsecond: it ends ok, the energy error bounded as the
// element runs' (measured 7e-3 over the whole run).
TEST(SphCoupling, HypervelocityReleaseKeepsTheEnergyLedger) {
  const Scene scene =
      load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json",
                 {"projectile.diameter_mm=3.6281000000000003", "projectile.velocity_km_s=14", "time.end_us=1",
                  "time.snapshots_us=[]", "output.hdf5=false", "output.pictures=false", "solver.particle_kind=sph"});
  Simulation sim(scene, {});
  const RunResult r = sim.run();
  std::printf("14 km/s: %ld steps, %d particles, energy error %.2e\n", r.steps, r.particles, r.energy_error);
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  EXPECT_GT(r.particles, 100);
  EXPECT_LT(r.energy_error, 0.02);
}

// The three Whipple runs at 14 km/s that ended the SPH campaign's last velocity in error (a
// collapsed step twice, "compressed beyond the equation of state's range" once: a vaporised
// particle expanding without bound, and the axis correction feeding a hot particle's own pressure
// back; sph_axisymmetric.hpp SphParams::min_density_fraction). Run whole, each must end ok with
// the energy ledger within 1% (they reach 1.2e-3 to 2.2e-3; 1.5e-3 to 2.0e-3 before intact
// particles). (The momentum error is not asserted: the plates' fixed edges take momentum out once
// the wave reaches them, 4e-5 to 4e-4 here and 4% in a DES run to 60 us.)
TEST(SphCoupling, VaporisedDebrisAt14KmsRunsToTheEnd) {
  for (const char* d : {"3.6031", "3.6281", "3.6531"}) {
    const Scene scene =
        load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json",
                   {std::string("projectile.diameter_mm=") + d, "projectile.velocity_km_s=14", "time.snapshots_us=[]",
                    "output.hdf5=false", "output.pictures=false", "solver.particle_kind=sph"});
    Simulation sim(scene, {});
    const RunResult r = sim.run();
    std::printf("14 km/s, %s mm: %s, %ld steps, %d particles, t %.2f us, energy error %.2e, momentum error %.1e\n", d,
                r.error.c_str(), r.steps, r.particles, r.time * 1e6, r.energy_error, r.momentum_error);
    ASSERT_EQ(r.status, RunStatus::ok) << d << " mm: " << r.error;
    EXPECT_LT(r.energy_error, 0.01) << d;
    // Every step's size was set by one constraint, and the run says which (RunResult).
    const auto& by = r.steps_limited_by;
    std::printf("  steps limited by the elements %ld, solid contact %ld, particle contact %ld, SPH %ld\n", by[0], by[1],
                by[2], by[3]);
    EXPECT_EQ(by[0] + by[1] + by[2] + by[3], r.steps) << d;
    // And how far its steps fell below the elements' own (time_step_control.hpp).
    std::printf("  steps over the elements' CFL alone %.3f, %.1f%% within 1.5x, worst %.2fx\n",
                r.steps_over_element_cfl, 100 * r.steps_within_1_5_element_cfl, r.worst_step_vs_element_cfl);
    EXPECT_GE(r.steps_over_element_cfl, 1.0) << d;
    EXPECT_LE(r.steps_over_element_cfl, r.worst_step_vs_element_cfl) << d;
    EXPECT_GE(r.steps_within_1_5_element_cfl, by[0] / static_cast<double>(r.steps)) << d;
  }
}
