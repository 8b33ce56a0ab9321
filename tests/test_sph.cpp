// SPH core (issue 13, first slice), verified on its own: the kernel, the neighbour search, and the
// axisymmetric solid formulation against a Hugoniot, the conservation laws, the hoop terms' ring
// mode and the axis (docs/solver.md "SPH particles" records the figures).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "part_model.hpp"
#include "sph_axisymmetric.hpp"
#include "sph_kernel.hpp"
#include "sph_neighbours.hpp"
#include "test_support.hpp"

using namespace hvi;

namespace {

// The part model of AA6061-T6 (configs/materials/aa6061-t6.json) through the scene's part code.
PartModel aa6061_model(EosKind eos, StrengthKind strength) {
  Scene scene = test::blocks_scene("sph", 1.0);
  scene.parts = {test::block("p", 0, 1, 0, 1, 1, 1, eos, strength)};
  return part_models(scene)[0];
}

// A block of rings on a square lattice of spacing dx: each particle is a cell of the block, with
// its exact mass per radian rho0 Int r dA = rho0 r_c dx^2.
void add_block(SphParticleStore& P, const PartModel& model, int part, double r0, double r1, double z0, double z1,
               double dx, double vr, double vz) {
  const int nr = static_cast<int>(std::lround((r1 - r0) / dx)), nz = static_cast<int>(std::lround((z1 - z0) / dx));
  for (int kz = 0; kz < nz; ++kz)
    for (int kr = 0; kr < nr; ++kr) {
      const double r = r0 + (kr + 0.5) * dx, z = z0 + (kz + 0.5) * dx;
      P.r.push_back(r);
      P.z.push_back(z);
      P.vr.push_back(vr);
      P.vz.push_back(vz);
      P.mass.push_back(model.density0 * r * dx * dx);
      P.density.push_back(model.density0);
      P.part.push_back(part);
      P.fractured.push_back(0);
      P.viscosity_factor.push_back(1.0);  // not stepped yet: full viscosity (SphParams::shear_limiter)
      P.temperature.push_back(model.strength.t_ref);
      for (auto* v : {&P.h, &P.section_radius, &P.pressure, &P.s_rr, &P.s_zz, &P.s_tt, &P.s_rz, &P.plastic_strain,
                      &P.damage, &P.energy, &P.sound_speed})
        v->push_back(0.0);
    }
}

struct SphRun {
  int steps = 0;
  double t = 0;
  SphTotals first, last;
  std::string error;
};

// Steps to t_end; `each` sees the state after every step.
SphRun run_sph(SphParticleStore& P, const std::vector<PartModel>& models, const SphParams& params, double t_end,
               const std::function<void(double, const SphStep&)>& each = {}) {
  SphWorkspace work;
  SphRun run;
  const SphMaterials materials(models);
  double dt = initialise_sph(P, materials, params, work);
  while (run.t < t_end) {
    const SphStep step = advance_sph(P, materials, params, work, dt);
    if (!step.error.empty()) {
      run.error = step.error;
      return run;
    }
    run.t += dt;
    if (run.steps == 0) run.first = step.totals;
    run.last = step.totals;
    ++run.steps;
    if (each) each(run.t, step);
    dt = std::min(step.dt_next, 1.05 * dt);  // the step may grow by 5% a cycle
  }
  return run;
}

}  // namespace

// The kernel integrates to one in 1, 2 and 3 dimensions (radial quadrature of the shared shape) and
// its slope is the derivative of its value (central differences): the pointwise code the
// axisymmetric form and a later 3D form share.
TEST(SphKernel, NormalisedAndSlopeIsTheDerivative) {
  const double h = 0.7;
  const int steps = 20000;
  double one_d = 0, two_d = 0, three_d = 0;
  for (int k = 0; k < steps; ++k) {
    const double x = (k + 0.5) * kSphSupport * h / steps, dx = kSphSupport * h / steps;
    one_d += 2.0 * sph_kernel<1>(x, h) * dx;
    two_d += 2.0 * std::numbers::pi * x * sph_kernel<2>(x, h) * dx;
    three_d += 4.0 * std::numbers::pi * x * x * sph_kernel<3>(x, h) * dx;
  }
  EXPECT_NEAR(one_d, 1.0, 1e-7);
  EXPECT_NEAR(two_d, 1.0, 1e-7);
  EXPECT_NEAR(three_d, 1.0, 1e-7);
  for (double q : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
    const double eps = 1e-6 * h, x = q * h;
    const double numeric = (sph_kernel_rz(x + eps, h) - sph_kernel_rz(x - eps, h)) / (2 * eps);
    EXPECT_NEAR(sph_kernel_slope_rz(x, h), numeric, 1e-6 * std::abs(numeric)) << "q = " << q;
  }
  EXPECT_EQ(sph_kernel_rz(2.0 * h, h), 0.0);
  EXPECT_EQ(sph_kernel_slope_rz(2.0 * h, h), 0.0);
}

// The cell list finds exactly the brute-force pairs of random points with smoothing lengths
// varying by a factor of four (the support is 2 max(h_i, h_j), so the cell must be 2 h_max wide).
TEST(SphNeighbours, CellListMatchesBruteForce) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pos(-1.0, 3.0), hh(0.02, 0.08);
  const int n = 3000;
  std::vector<double> r(n), z(n), h(n);
  for (int k = 0; k < n; ++k) {
    r[k] = pos(rng);
    z[k] = 0.5 * pos(rng);
    h[k] = hh(rng);
  }
  SphCellList cells;
  SphPairs fast, slow;
  find_sph_pairs(n, r.data(), z.data(), h.data(), cells, fast);
  find_sph_pairs_brute_force(n, r.data(), z.data(), h.data(), slow);
  std::set<std::pair<int, int>> a, b;
  for (int k = 0; k < fast.size(); ++k) {
    ASSERT_LT(fast.i[k], fast.j[k]);
    a.insert({fast.i[k], fast.j[k]});
  }
  for (int k = 0; k < slow.size(); ++k) b.insert({slow.i[k], slow.j[k]});
  std::printf("pairs: cell list %d, brute force %d\n", fast.size(), slow.size());
  EXPECT_GT(slow.size(), 5 * n);  // the test means something: many pairs, many cells
  EXPECT_EQ(static_cast<int>(a.size()), fast.size());  // no pair twice
  EXPECT_EQ(a, b);
}

// Symmetric AA6061-T6 flyer plate at 2 km/s in SPH alone (Mie–Grüneisen, MJC): a slab 20 mm wide
// far from the axis (r = 50–70 mm), so the hoop terms are small and the centre stays in uniaxial
// strain until the lateral release from the slab's edges arrives (~7 mm in 1 us at the shocked
// sound speed). Behind the shock u_p = V/2 and the pressure is the Hugoniot's rho0 (c0 + s u_p) u_p
// = 17.93 GPa; both within 2% (the elements reach 3%, tests/test_wave_verification.cpp). Averaged
// over the central 4 mm at depths 1.5–4 mm, behind the smeared front and ahead of the flyer's
// rear-face release.
TEST(SphVerification, FlyerPlateHugoniotPressure) {
  const PartModel model = aa6061_model(EosKind::mie_gruneisen, StrengthKind::mjc);
  const double dx = 0.2e-3, speed = 2000.0;
  SphParticleStore P;
  add_block(P, model, 0, 50e-3, 70e-3, 0.0, 4e-3, dx, 0.0, -speed);
  add_block(P, model, 1, 50e-3, 70e-3, -8e-3, 0.0, dx, 0.0, 0.0);
  const SphRun run = run_sph(P, {model, model}, SphParams{}, 1.0e-6);
  ASSERT_TRUE(run.error.empty()) << run.error;
  double p = 0, up = 0;
  int count = 0;
  for (int i = 0; i < P.size(); ++i) {
    if (P.part[i] != 1 || std::abs(P.r[i] - 60e-3) > 2e-3 || P.z[i] < -4e-3 || P.z[i] > -1.5e-3) continue;
    p += P.pressure[i];
    up += -P.vz[i];
    ++count;
  }
  ASSERT_GT(count, 50);
  p /= count;
  up /= count;
  const double u = 0.5 * speed, hugoniot = 2700.0 * (5240.0 + 1.40 * u) * u;
  std::printf(
      "SPH flyer plate: %d particles, %d steps; pressure %.3f GPa, Hugoniot %.3f GPa (%.2f%%), u_p %.1f m/s "
      "(%.2f%%)\n",
      P.size(), run.steps, p / 1e9, hugoniot / 1e9, 100 * (p / hugoniot - 1), up, 100 * (up / u - 1));
  EXPECT_NEAR(p, hugoniot, 0.02 * hugoniot);
  EXPECT_NEAR(up, u, 0.02 * u);
}

// An isolated SPH body: a 4 mm cylinder at 1 km/s into a 12 mm disc, both on the axis (so the
// mirror is in play), Mie–Grüneisen and MJC plasticity, for 2 us. Mass per particle is constant;
// the pair forces are equal and opposite and the mirror's axial forces cancel in pairs, so the
// axial momentum is conserved to round-off; the energy (kinetic + internal, viscous heating
// included) only to the leapfrog's second-order phase error between the work of the forces and
// the material update's work.
TEST(SphVerification, IsolatedImpactConservesMassMomentumAndEnergy) {
  const PartModel model = aa6061_model(EosKind::mie_gruneisen, StrengthKind::mjc);
  const double dx = 0.2e-3;
  SphParticleStore P;
  add_block(P, model, 0, 0.0, 2e-3, 0.0, 4e-3, dx, 0.0, -1000.0);
  add_block(P, model, 1, 0.0, 6e-3, -3e-3, 0.0, dx, 0.0, 0.0);
  double mass0 = 0, pz0 = 0, e0 = 0;
  for (int i = 0; i < P.size(); ++i) {
    mass0 += P.mass[i];
    pz0 += P.mass[i] * P.vz[i];
    e0 += 0.5 * P.mass[i] * P.vz[i] * P.vz[i];
  }
  double worst_momentum = 0, worst_energy = 0;
  const SphRun run = run_sph(P, {model, model}, SphParams{}, 2e-6, [&](double, const SphStep& s) {
    worst_momentum = std::max(worst_momentum, std::abs(s.totals.momentum_z - pz0) / std::abs(pz0));
    worst_energy = std::max(worst_energy, std::abs(s.totals.kinetic + s.totals.internal - e0) / e0);
  });
  ASSERT_TRUE(run.error.empty()) << run.error;
  double r_min = 1e30, plastic = 0;
  for (int i = 0; i < P.size(); ++i) {
    r_min = std::min(r_min, P.r[i]);
    plastic = std::max(plastic, P.plastic_strain[i]);
  }
  std::printf(
      "SPH impact: %d particles, %d steps; mass error %.2e, momentum error %.2e, energy error %.2e "
      "(kinetic %.3f of initial), max plastic strain %.2f, r_min %.3f mm\n",
      P.size(), run.steps, std::abs(run.last.mass - mass0) / mass0, worst_momentum, worst_energy, run.last.kinetic / e0,
      plastic, r_min * 1e3);
  EXPECT_EQ(run.last.mass, mass0);
  EXPECT_LT(worst_momentum, 1e-12);
  EXPECT_LT(worst_energy, 1e-2);
  EXPECT_LT(run.last.kinetic, 0.9 * e0);  // the impact happened: the bodies exchanged energy
  EXPECT_GT(plastic, 0.05);  // and plastically
  EXPECT_GT(r_min, 0.0);
}

// Breathing mode of a thin free ring (R = 50 mm, 1 mm x 1 mm section, 4 x 4 particles): only the
// hoop terms restore it, at omega = sqrt(E/rho) / R (the element test
// ThinRingBreathingModeChecksHoopTerms checks the same). Period within 1%, energy within 0.1%.
TEST(SphVerification, ThinRingBreathingModeChecksHoopTerms) {
  const PartModel model = aa6061_model(EosKind::linear, StrengthKind::elastic);
  const double R = 50e-3, dx = 0.25e-3;
  SphParticleStore P;
  add_block(P, model, 0, R - 0.5e-3, R + 0.5e-3, 0.0, 1e-3, dx, 1.0, 0.0);
  std::vector<double> t, v;
  const SphRun run = run_sph(P, {model}, SphParams{}, 130e-6, [&](double time, const SphStep&) {
    double mv = 0, m = 0;
    for (int i = 0; i < P.size(); ++i) {
      mv += P.mass[i] * P.vr[i];
      m += P.mass[i];
    }
    t.push_back(time);
    v.push_back(mv / m);
  });
  ASSERT_TRUE(run.error.empty()) << run.error;
  const std::vector<double> crossings = test::downward_zero_crossings(t, v);
  ASSERT_GE(crossings.size(), 2u);
  const double period = crossings[1] - crossings[0];
  const double expected = test::ring_breathing_period(R, test::aa6061());
  const double e0 = run.first.kinetic + run.first.internal, e1 = run.last.kinetic + run.last.internal;
  std::printf("SPH ring: period %.4f us, closed form %.4f us (%.3f%%), energy change %.2e over %d steps\n",
              period * 1e6, expected * 1e6, 100 * (period / expected - 1), (e1 - e0) / e0, run.steps);
  EXPECT_NEAR(period, expected, 0.01 * expected);
  EXPECT_LT(std::abs(e1 - e0), 1e-3 * e0);  // elastic and smooth: the energy is kept (the elements' bound)
}

// The axis in a uniform state: a long elastic cylinder (R = 3 mm, 30 rings across, on the axis)
// translating at 100 m/s while it is squeezed uniformly, v_r = -rate r. Until the release from its
// free surface arrives (R / c_L = 0.47 us) the exact solution stays uniform: no force anywhere,
// each ring keeps its velocity, r = r0 (1 - rate t), density rho0 / (1 - rate t)^2 — whatever the
// distance to the axis. So the rings next to the axis must neither gain nor lose mass (their
// density stays the bulk's), nor drift off the axis or across it, and the axial momentum is kept
// to round-off. Read at 0.3 us over the middle third of the length (the end releases have not
// reached it), the two rows nearest the axis against rows 4–9; with the axis correction off, the
// same rows show what it corrects.
namespace {
struct AxisRun {
  double drift = 0;  // largest |mean r / r_exact - 1| of the two rows nearest the axis
  double density_gap = 0;  // (rho of those rows - rho of rows 4–9) / rho of rows 4–9
  double momentum_error = 0;
  double r_min = 0;
  std::string error;
};

AxisRun squeeze_cylinder_on_axis(bool axis_correction) {
  const PartModel model = aa6061_model(EosKind::linear, StrengthKind::elastic);
  const double dx = 0.1e-3, rate = 2e4, t_end = 0.3e-6;
  SphParticleStore P;
  add_block(P, model, 0, 0.0, 3e-3, 0.0, 12e-3, dx, 0.0, 100.0);
  for (int i = 0; i < P.size(); ++i) P.vr[i] = -rate * P.r[i];
  const std::vector<double> r0 = P.r;
  double pz0 = 0;
  for (int i = 0; i < P.size(); ++i) pz0 += P.mass[i] * P.vz[i];
  SphParams params;
  params.axis_correction = axis_correction;
  AxisRun out;
  const SphRun run = run_sph(P, {model}, params, t_end, [&](double, const SphStep& s) {
    out.momentum_error = std::max(out.momentum_error, std::abs(s.totals.momentum_z - pz0) / pz0);
  });
  out.error = run.error;
  double drift[2] = {0, 0}, rho_axis = 0, rho_bulk = 0;
  int rows[2] = {0, 0}, n_bulk = 0;
  out.r_min = 1e30;
  for (int i = 0; i < P.size(); ++i) {
    out.r_min = std::min(out.r_min, P.r[i]);
    const double z_mid = P.z[i] - 100.0 * run.t;
    if (z_mid < 4e-3 || z_mid > 8e-3) continue;
    const int row = static_cast<int>(r0[i] / dx);
    if (row < 2) {
      drift[row] += P.r[i] / (r0[i] * (1.0 - rate * run.t)) - 1.0;
      ++rows[row];
      rho_axis += P.density[i];
    } else if (row >= 4 && row < 10) {
      rho_bulk += P.density[i];
      ++n_bulk;
    }
  }
  out.drift = std::max(std::abs(drift[0] / rows[0]), std::abs(drift[1] / rows[1]));
  rho_axis /= rows[0] + rows[1];
  rho_bulk /= n_bulk;
  out.density_gap = rho_axis / rho_bulk - 1.0;
  const double rho_exact = model.density0 / ((1.0 - rate * run.t) * (1.0 - rate * run.t));
  std::printf(
      "axis (correction %s): rows 4-9 density %.2f kg/m3, exact %.2f; the two rows at the axis drift %.2f%% "
      "off their path, density %+.2f%% of the bulk's; momentum error %.1e, r_min %.4f mm\n",
      axis_correction ? "on" : "off", rho_bulk, rho_exact, 100 * out.drift, 100 * out.density_gap, out.momentum_error,
      out.r_min * 1e3);
  return out;
}
}  // namespace

// Tolerances: the axis rows' path within 0.5% and density within 1% of the bulk's (the bulk's own
// compression is 1.2%; the SPH error at a boundary row is of the order of the kernel's own
// truncation, measured 0.2% and 0.5%); the correction must at least halve the drift it is there for.
TEST(SphVerification, AxisKeepsAUniformStateUniform) {
  const AxisRun on = squeeze_cylinder_on_axis(true);
  ASSERT_TRUE(on.error.empty()) << on.error;
  EXPECT_LT(on.drift, 5e-3);
  EXPECT_LT(std::abs(on.density_gap), 1e-2);
  EXPECT_LT(on.momentum_error, 1e-12);
  EXPECT_GT(on.r_min, 0.0);
  const AxisRun off = squeeze_cylinder_on_axis(false);
  ASSERT_TRUE(off.error.empty()) << off.error;
  EXPECT_GT(off.drift, 2.0 * on.drift);
}

// An intact particle fractures as its element would have (sph_materials.hpp). A thin ring
// (R = 50 mm, 1 mm square section, 10 x 10 particles) thrown outward at 1.5 km/s flows plastically
// in uniaxial hoop tension, sigma_tt = sigma_eq = sigma_0, with the yield made constant (no
// hardening, rate or heating terms) so the Cockcroft–Latham integral is closed-form: omega =
// sigma_0 eps_p / Wc reaches 1 at eps_p = Wc / sigma_0 = 0.950, a hoop strain ln(r / R) of that
// plus the elastic sigma_0 / E (0.004). The flow is isochoric (the ring thins in its section as it
// stretches round the hoop), so Balsara's limiter (SphParams::shear_limiter) leaves the viscosity
// almost nothing of it, and the particles fracture about the closed form: measured 0.930 to 0.976
// against 0.954, mean 0.9539 (-0.04%). What scatter is left is the first-order error of the corrected
// gradient at the section's free surfaces, so each particle within 5% of the closed form and their
// mean within 1%. Without the limiter the viscosity resists the section's smooth contraction with
// about alpha rho c h eps_dot / 2, 28 MPa at the start and 10 MPa at fracture (h and v / r both
// fall as the ring grows), which the section balances with as much in-plane tension; that adds to
// sigma_1 and fractures every particle early (measured 0.911 to 0.950, mean 0.931), which the test checks
// too, so that what the limiter removes stays measured. Once fractured, with no strength and no
// tension, the ring coasts: the radial velocity changes by less than 0.1% over the next 5 us (the
// hoop stress took 1.2 m/s per us before, 0.4% in 5 us). The energy is kept within 0.1%, as for
// the elastic ring above (measured: 2e-6). This needs the gradient correction
// (SphParams::gradient_correction; off in runs, where intact particles are lone folded elements):
// with the plain sums the free surfaces drag the section into tension and its outer rows fracture
// at about a third of the strain, which the test checks too, so that the deficit the correction
// removes stays measured.
TEST(SphVerification, IntactRingFracturesAtTheCockcroftLathamStrain) {
  PartModel model = aa6061_model(EosKind::mie_gruneisen, StrengthKind::mjc);
  model.strength.jc.q1_pa = model.strength.jc.q2_pa = 0.0;
  model.strength.jc.rate_sensitivity = 0.0;
  model.strength.heating_factor = 0.0;
  ASSERT_GT(model.cockcroft_latham_wc, 0.0);
  const double sigma0 = model.strength.jc.yield_pa, E = 2.0 * model.shear_modulus * (1.0 + 0.33);
  const double expected_strain = model.cockcroft_latham_wc / sigma0 + sigma0 / E;
  const double R = 50e-3, dx = 0.1e-3, v0 = 1500.0;
  SphParticleStore start;
  add_block(start, model, 0, R - 0.5e-3, R + 0.5e-3, 0.0, 1e-3, dx, v0, 0.0);
  const int n = start.size();
  struct Fractures {
    int count = 0;
    double first = -1, last = -1, mean = 0, v_fractured = 0, v_after = 0, energy_change = 0;
    SphParticleStore end;
  };
  auto run_ring = [&](bool shear_limiter) {
    Fractures f;
    SphParticleStore P = start;
    auto mean_radius_and_speed = [&](double& r, double& v) {
      double m = 0;
      r = v = 0;
      for (int i = 0; i < n; ++i) {
        m += P.mass[i];
        r += P.mass[i] * P.r[i];
        v += P.mass[i] * P.vr[i];
      }
      r /= m;
      v /= m;
    };
    double t_fractured = -1;
    SphParams params;
    params.gradient_correction = true;
    params.shear_limiter = shear_limiter;
    const SphRun run = run_sph(P, {model}, params, 80e-6, [&](double t, const SphStep& step) {
      double r, v;
      mean_radius_and_speed(r, v);
      for (const SphStep::Fracture& fr : step.fractures) {
        EXPECT_EQ(fr.mode, FailureMode::cockcroft_latham);
        if (f.first < 0) f.first = std::log(r / R);
        f.last = std::log(r / R);
        f.mean += std::log(r / R) / n;
      }
      f.count += static_cast<int>(step.fractures.size());
      if (f.count == n && t_fractured < 0) {
        t_fractured = t;
        f.v_fractured = v;
      }
      if (t_fractured > 0 && t < t_fractured + 5e-6) f.v_after = v;
    });
    EXPECT_TRUE(run.error.empty()) << run.error;
    const double e0 = run.first.kinetic + run.first.internal, e1 = run.last.kinetic + run.last.internal;
    f.energy_change = (e1 - e0) / e0;
    f.end = P;
    std::printf(
        "intact SPH ring, shear limiter %s: %d of %d particles fractured at hoop strains %.4f to %.4f (mean %.4f), "
        "closed form %.4f; radial speed %.1f m/s at the last fracture, %.1f m/s 5 us later; energy change %.2e\n",
        shear_limiter ? "on" : "off", f.count, n, f.first, f.last, f.mean, expected_strain, f.v_fractured, f.v_after,
        f.energy_change);
    return f;
  };
  const Fractures limited = run_ring(true);
  ASSERT_EQ(limited.count, n);
  EXPECT_GT(limited.first, 0.95 * expected_strain);
  EXPECT_LT(limited.last, 1.05 * expected_strain);
  EXPECT_NEAR(limited.mean, expected_strain, 0.01 * expected_strain);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(limited.end.s_rr[i], 0.0);
    EXPECT_GE(limited.end.pressure[i], 0.0);
  }
  EXPECT_NEAR(limited.v_after, limited.v_fractured, 1e-3 * limited.v_fractured);
  EXPECT_LT(std::abs(limited.energy_change), 1e-3);

  // The unlimited viscosity: every particle early, none more than 9% (its in-plane stress above).
  const Fractures unlimited = run_ring(false);
  ASSERT_EQ(unlimited.count, n);
  EXPECT_GT(unlimited.first, 0.91 * expected_strain);
  EXPECT_LT(unlimited.last, expected_strain);

  // The plain sums: the first fracture below half the closed form.
  SphParticleStore plain = start;
  double plain_first = -1;
  const SphRun uncorrected = run_sph(plain, {model}, SphParams{}, 40e-6, [&](double, const SphStep& step) {
    if (plain_first >= 0 || step.fractures.empty()) return;
    double m = 0, r = 0;
    for (int i = 0; i < n; ++i) {
      m += plain.mass[i];
      r += plain.mass[i] * plain.r[i];
    }
    plain_first = std::log(r / m / R);
  });
  ASSERT_TRUE(uncorrected.error.empty()) << uncorrected.error;
  std::printf("without the gradient correction: first fracture at hoop strain %.4f\n", plain_first);
  EXPECT_GT(plain_first, 0.0);
  EXPECT_LT(plain_first, 0.5 * expected_strain);
}
