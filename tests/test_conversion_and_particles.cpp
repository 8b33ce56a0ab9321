// Tier 2 (conservation): element-to-particle conversion and particle contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "energy_ledger.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

using namespace hvi;
using test::block;

namespace {

struct Totals {
  double mass = 0, momentum_z = 0, kinetic = 0;
};

// True ring masses per radian of live nodes and of particles.
Totals totals(const Simulation& sim) {
  Totals t;
  const NodeStore& n = sim.state().nodes;
  for (int i = 0; i < n.size(); ++i) {
    t.mass += n.mass[i];
    t.momentum_z += n.mass[i] * n.vz[i];
    t.kinetic += 0.5 * n.mass[i] * (n.vr[i] * n.vr[i] + n.vz[i] * n.vz[i]);
  }
  const ParticleStore& p = sim.state().particles;
  for (int i = 0; i < p.size(); ++i) {
    t.mass += p.mass[i];
    t.momentum_z += p.mass[i] * p.vz[i];
    t.kinetic += 0.5 * p.mass[i] * (p.vr[i] * p.vr[i] + p.vz[i] * p.vz[i]);
  }
  return t;
}

}  // namespace

// SPEC §1 / issue 3: mass and linear momentum are conserved through conversion to 1e-10; the
// kinetic energy the node shares lose is exactly what the ledger books as "eroded". With
// solver.particles_per_element = n^2 ("more if a scene asks") each element becomes n^2 particles
// inside its own cell, the same totals.
class Conversion : public ::testing::TestWithParam<int> {};

TEST_P(Conversion, ConservesMassAndMomentumAndBooksErodedEnergy) {
  const int per_element = GetParam();
  Scene scene = test::blocks_scene("conversion", 1.0);
  scene.solver.particles_per_element = per_element;
  auto flyer = block("flyer", 0, 2.0, 0.0, 2.0, 8, 8, EosKind::mie_gruneisen, StrengthKind::mjc);
  flyer.velocity_z = -1500.0;
  auto target = block("target", 0, 3.0, -2.0, -0.01, 12, 8, EosKind::mie_gruneisen, StrengthKind::mjc);
  scene.parts = {flyer, target};
  Simulation sim(scene, {});
  sim.begin();
  for (int k = 0; k < 60; ++k) ASSERT_TRUE(sim.step());  // velocities now vary from node to node
  const Totals before = totals(sim);
  const double eroded_before = energy_ledger(sim.state()).eroded;
  // Convert a patch at the interface, including elements on the axis and some sharing nodes.
  std::vector<int> patch;
  const int particles_before = sim.state().particles.size();
  for (int e = 0; e < sim.state().elems.size(); ++e) {
    if (!sim.state().elems.alive[e]) continue;
    double zc = 0;
    for (int n : sim.state().elems.nodes[e]) zc += 0.25 * sim.state().nodes.z[n];
    if (std::abs(zc) < 0.6e-3) patch.push_back(e);
  }
  ASSERT_GT(patch.size(), 10u);
  std::vector<std::array<double, 4>> boxes;  // r0, r1, z0, z1 of each patch element
  for (int e : patch) {
    std::array<double, 4> b{1e9, -1e9, 1e9, -1e9};
    for (int n : sim.state().elems.nodes[e]) {
      b[0] = std::min(b[0], sim.state().nodes.r[n]);
      b[1] = std::max(b[1], sim.state().nodes.r[n]);
      b[2] = std::min(b[2], sim.state().nodes.z[n]);
      b[3] = std::max(b[3], sim.state().nodes.z[n]);
    }
    boxes.push_back(b);
  }
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), patch);
  const Totals after = totals(sim);
  ASSERT_EQ(sim.state().particles.size(), particles_before + per_element * static_cast<int>(patch.size()));
  for (std::size_t k = 0; k < patch.size(); ++k)
    for (int j = 0; j < per_element; ++j) {
      const int i = particles_before + static_cast<int>(k) * per_element + j;
      EXPECT_EQ(sim.state().particles.element[i], patch[k]);
      EXPECT_GE(sim.state().particles.r[i], boxes[k][0]);
      EXPECT_LE(sim.state().particles.r[i], boxes[k][1]);
      EXPECT_GE(sim.state().particles.z[i], boxes[k][2]);
      EXPECT_LE(sim.state().particles.z[i], boxes[k][3]);
    }
  EXPECT_NEAR(after.mass, before.mass, 1e-10 * before.mass);
  EXPECT_NEAR(after.momentum_z, before.momentum_z, 1e-10 * std::abs(before.momentum_z));
  const double eroded = (energy_ledger(sim.state()).eroded - eroded_before) / (2 * M_PI);  // per radian
  EXPECT_GE(eroded, 0.0);
  EXPECT_NEAR(before.kinetic - after.kinetic, eroded, 1e-9 * before.kinetic);
  // Nodes left without elements carry nothing.
  for (int n = 0; n < sim.state().nodes.size(); ++n) {
    if (sim.state().nodes.mass[n] == 0.0) {
      EXPECT_EQ(sim.state().nodes.vz[n], 0.0);
    }
  }
  // ...and the run goes on, balancing its ledger, with particles in contact with the new faces.
  while (sim.step()) {}
  const RunResult r = sim.finish();
  EXPECT_EQ(r.status, RunStatus::ok) << r.error;
  EXPECT_LT(r.energy_error, 0.02);
  EXPECT_LT(r.momentum_error, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(ParticlesPerElement, Conversion, ::testing::Values(1, 4, 9));

// An element with a node pushed across the axis (r < 0; seen on a 3 x 3 Whipple wall) has
// sub-cells of negative ring volume Int r dA: split n x n they would be particles of negative mass
// (the 8.75 mm run that had them failed with a collapsed step). Such an element gives its one
// particle, with the element's whole mass.
TEST(Conversion, ElementAcrossTheAxisGivesOneParticleOfPositiveMass) {
  Scene scene = test::blocks_scene("across the axis", 1.0);
  scene.solver.particles_per_element = 9;
  scene.parts = {block("block", 0.0, 1.0, 0.0, 1.0, 4, 4, EosKind::linear, StrengthKind::elastic)};
  Simulation sim(scene, {});
  sim.begin();
  NodeStore& n = sim.state().nodes;
  const auto& corner = sim.state().elems.nodes[0];  // the element at r = 0..0.25 mm, z = 0..0.25 mm
  int axis_node = -1;
  for (int k : corner)
    if (n.r[k] == 0.0 && (axis_node < 0 || n.z[k] < n.z[axis_node])) axis_node = k;
  ASSERT_GE(axis_node, 0);
  n.r[axis_node] = -0.2e-3;  // still convex, positive area and volume, but reaching across the axis
  const double element_mass = sim.state().elems.mass[0];
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), {0});
  const ParticleStore& p = sim.state().particles;
  ASSERT_EQ(p.size(), 1);
  EXPECT_GT(p.mass[0], 0.0);
  EXPECT_DOUBLE_EQ(p.mass[0], element_mass);
  EXPECT_GT(p.r[0], 0.0);
}

namespace {

// Two single-cell blocks flying at each other, converted to particles at once: a particle pair.
Simulation& particle_pair(std::unique_ptr<Simulation>& holder, Scene& scene, double damping) {
  scene = test::blocks_scene("pair", 10.0);  // 1 mm apart, closing at 200 m/s: contact at ~5 us
  auto a = block("a", 5.0, 5.25, 0.5, 0.75, 1, 1, EosKind::linear, StrengthKind::elastic);
  a.velocity_z = -100.0;
  auto b = block("b", 5.0, 5.25, -0.75, -0.5, 1, 1, EosKind::linear, StrengthKind::elastic);
  b.velocity_z = 100.0;
  scene.parts = {a, b};
  scene.solver.particle_damping = damping;
  holder = std::make_unique<Simulation>(scene, RunOptions{});
  holder->begin();
  convert_elements(holder->state(), ConversionParams::from(holder->scene().solver), {0, 1});
  return *holder;
}

}  // namespace

// Head-on collision of two equal ring particles: momentum exact; without damping the kinetic
// energy comes back (elastic spring), with damping ratio zeta the rebound speed ratio is the
// linear spring-dashpot restitution e = exp(-zeta pi / sqrt(1 - zeta^2)).
TEST(ParticleContact, HeadOnCollisionRestitution) {
  for (double zeta : {0.0, 0.3}) {
    Scene scene;
    std::unique_ptr<Simulation> holder;
    Simulation& sim = particle_pair(holder, scene, zeta);
    const Totals start = totals(sim);
    while (sim.step()) {}
    const RunResult r = sim.finish();
    ASSERT_EQ(r.status, RunStatus::ok) << r.error;
    const ParticleStore& p = sim.state().particles;
    ASSERT_EQ(p.size(), 2);
    const Totals end = totals(sim);
    EXPECT_NEAR(end.momentum_z, start.momentum_z, 1e-12 * start.kinetic);
    const double rebound = (p.vz[0] - p.vz[1]) / 200.0;  // separating: a moves up, b down
    // The normal force is clamped at zero (no attraction), so the pair separates when the force
    // vanishes: restitution of the clamped linear spring–dashpot (Schwager & Pöschel, PRE 2007),
    // e = exp(-(beta/w)(pi - atan(2 beta w / (w^2 - beta^2)))), beta = zeta w0, w = w0 sqrt(1 - zeta^2).
    const double w = std::sqrt(1 - zeta * zeta), beta = zeta;
    const double expected =
        zeta == 0.0 ? 1.0 : std::exp(-(beta / w) * (M_PI - std::atan(2 * beta * w / (w * w - beta * beta))));
    std::printf("zeta %.1f: restitution %.4f, expected %.4f; ledger energy error %.2e\n", zeta, rebound, expected,
                r.energy_error);
    // A contact resolved in ~10 steps: a few percent of discretisation error.
    EXPECT_NEAR(rebound, expected, 0.03);
    EXPECT_LT(r.energy_error, 1e-3);  // the ledger books the dashpot's work as contact energy
  }
}

// A particle dropped on a plate's face bounces off it without passing through, the pair
// conserves axial momentum (the plate is free: no held edge), and the ledger balances. The plate's
// faces (0.125 mm) resolve the particle (0.25 mm across): on faces as wide as the particle, the
// point load rings grid-scale modes that the ledger follows only to second order (measured: 4%
// with 0.25 mm faces, 0.7% with 0.125 mm, 0.5% with 0.0625 mm when the particle leaves).
TEST(ParticleContact, ParticleBouncesOffAFace) {
  Scene scene = test::blocks_scene("bounce", 3.0);
  auto ball = block("ball", 2.0, 2.25, 0.3, 0.55, 1, 1, EosKind::linear, StrengthKind::elastic);
  ball.velocity_z = -200.0;
  auto plate = block("plate", 0.0, 4.0, -1.0, 0.0, 32, 8, EosKind::linear, StrengthKind::elastic);
  scene.parts = {ball, plate};
  scene.solver.particle_damping = 0.0;  // an elastic contact: the spring alone, which must give back what it took
  Simulation sim(scene, {});
  sim.begin();
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), {0});
  const Totals start = totals(sim);
  const double e0 = energy_ledger(sim.state()).total();
  double lowest = 1, error_at_release = -1;
  bool touched = false;
  while (sim.step()) {
    const ParticleStore& p = sim.state().particles;
    lowest = std::min(lowest, p.z[0] - p.radius[0]);
    if (p.z[0] - p.radius[0] < 0.0) touched = true;
    if (touched && error_at_release < 0 && p.z[0] - p.radius[0] > 0.0 && p.vz[0] > 0)
      error_at_release = std::abs(energy_ledger(sim.state()).total() - e0) / e0;
  }
  const RunResult r = sim.finish();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  EXPECT_GT(sim.state().particles.vz[0], 50.0);  // it came back up
  EXPECT_GT(lowest, -0.05e-3);  // and never sank more than 0.05 mm into the face
  const Totals end = totals(sim);
  EXPECT_NEAR(end.momentum_z, start.momentum_z, 1e-9 * std::abs(start.momentum_z));
  std::printf("energy error when the particle leaves the face %.2e, at the end %.2e\n", error_at_release,
              r.energy_error);
  ASSERT_GE(error_at_release, 0.0);
  EXPECT_LT(error_at_release, 0.01);
}

// A particle's spring against a face is k = s m* / tau^2, so it stops a particle arriving at v
// within v tau / sqrt(s). With tau the reference step dt_k for every particle, the n x n
// sub-particles of solver.particles_per_element (radius a / n) sank n times deeper relative to
// their size, and under the pressure of the debris behind them fine particles were pushed through
// the face into the wall's elements, which then no longer touched them. Each particle's tau is its
// own wave-transit time, dt_k / n (ParticleStore::contact_time_scale), so a lone particle stops
// within the same fraction of its radius at every grain. The three rows of a 3 x 3 element still
// press their front row deeper than a lone particle (the rows behind stop on it): measured 2.3
// times as deep relative to its radius, against 6.7 times (n = 3 times the pile's 2.2) before.
TEST(ParticleContact, FinerGrainSinksNoDeeperIntoAFaceRelativeToItsSize) {
  auto deepest_relative_penetration = [](int per_element) {
    Scene scene = test::blocks_scene("grain on a face", 0.6);
    scene.solver.particles_per_element = per_element;
    auto ball = block("ball", 1.0, 1.25, 0.05, 0.3, 1, 1, EosKind::linear, StrengthKind::elastic);
    ball.velocity_z = -2000.0;
    auto plate = block("plate", 0.0, 3.0, -1.0, 0.0, 24, 8, EosKind::linear, StrengthKind::elastic);
    scene.parts = {ball, plate};
    Simulation sim(scene, {});
    sim.begin();
    convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), {0});
    const NodeStore& n = sim.state().nodes;
    std::vector<int> face;  // the plate's front nodes, by radius
    for (int i = 0; i < n.size(); ++i)
      if (n.part[i] == 1 && std::abs(n.z[i]) < 1e-9) face.push_back(i);
    std::sort(face.begin(), face.end(), [&](int a, int b) { return n.r[a] < n.r[b]; });
    double deepest = 0;
    while (sim.step()) {
      const ParticleStore& p = sim.state().particles;
      for (int i = 0; i < p.size(); ++i) {
        // the face's height below the particle, interpolated between its two front nodes
        auto hi = std::lower_bound(face.begin(), face.end(), p.r[i], [&](int k, double r) { return n.r[k] < r; });
        if (hi == face.begin() || hi == face.end()) continue;
        const int a = *(hi - 1), b = *hi;
        const double t = (p.r[i] - n.r[a]) / (n.r[b] - n.r[a]);
        const double z_face = (1 - t) * n.z[a] + t * n.z[b];
        deepest = std::max(deepest, (p.nominal_radius[i] - (p.z[i] - z_face)) / p.nominal_radius[i]);
      }
    }
    EXPECT_EQ(sim.finish().status, RunStatus::ok);
    return deepest;
  };
  const double whole = deepest_relative_penetration(1), fine = deepest_relative_penetration(9);
  std::printf("deepest penetration / nominal radius: 1 particle per element %.3f, 3 x 3 %.3f\n", whole, fine);
  EXPECT_GT(whole, 0.05);  // it did press into the face
  EXPECT_LT(fine / whole, 3.0);  // the pile's factor, not n times it
  EXPECT_LT(fine, 0.3);  // far from the centre crossing the face (0.51 before)
}

// solver.face_load_split "mass": a particle on the plate's axis face loads the face's two nodes
// in the ratio N_a m_a : N_b m_b, so their accelerations from it stand as their shape functions,
// N_a : N_b, although the axis node has a quarter of its neighbour's mass (the volume-weighted
// lumping); the default split by N alone drives the axis node four times as hard per unit of
// shape function. Either way the nodes' forces sum to the particle's (momentum exact).
TEST(ParticleContact, MassWeightedFaceLoadAcceleratesTheFaceNodesByTheirShapeFunctions) {
  for (FaceLoadSplit split : {FaceLoadSplit::shape, FaceLoadSplit::mass}) {
    Scene scene = test::blocks_scene("axis bounce", 3.0);
    auto ball = block("ball", 0.0, 0.125, 0.3, 0.425, 1, 1, EosKind::linear, StrengthKind::elastic);
    ball.velocity_z = -200.0;
    auto plate = block("plate", 0.0, 4.0, -1.0, 0.0, 32, 8, EosKind::linear, StrengthKind::elastic);
    scene.parts = {ball, plate};
    scene.solver.particle_damping = 0.0;
    scene.solver.face_load_split = split;
    scene.solver.energy_error_limit = 1;
    Simulation sim(scene, {});
    sim.begin();
    convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), {0});
    const NodeStore& n = sim.state().nodes;
    int a = -1, b = -1;  // the plate's top face on the axis: (0, 0) to (0.125 mm, 0)
    for (int i = 0; i < n.size(); ++i) {
      if (std::abs(n.z[i]) > 1e-12) continue;
      if (std::abs(n.r[i]) < 1e-12) a = i;
      if (std::abs(n.r[i] - 0.125e-3) < 1e-12) b = i;
    }
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    const Totals start = totals(sim);
    int loaded_steps = 0;
    double worst = 0, mass_ratio = n.mass[b] / n.mass[a];
    while (sim.step()) {
      const ParticleStore& p = sim.state().particles;
      if (n.fz_contact[a] == 0.0 || n.fz_contact[b] == 0.0) continue;
      ++loaded_steps;
      // the contact point: the particle's centre projected on the face (which tilts as it bends)
      const double tr = n.r[b] - n.r[a], tz = n.z[b] - n.z[a];
      const double xi = ((p.r[0] - n.r[a]) * tr + (p.z[0] - n.z[a]) * tz) / (tr * tr + tz * tz);
      // acceleration ratio a_a / a_b from the contact, against N_a / N_b
      const double ratio = (n.fz_contact[a] / n.mass[a]) / (n.fz_contact[b] / n.mass[b]);
      const double shape_ratio = (1 - xi) / xi;
      const double expected = split == FaceLoadSplit::mass ? shape_ratio : shape_ratio * mass_ratio;
      worst = std::max(worst, std::abs(ratio / expected - 1));
    }
    const RunResult r = sim.finish();
    ASSERT_EQ(r.status, RunStatus::ok) << r.error;
    std::printf(
        "%s split: %d loaded steps, node mass ratio %.3f, worst acceleration-ratio error %.2e, energy error %.2e\n",
        split == FaceLoadSplit::mass ? "mass" : "shape", loaded_steps, mass_ratio, worst, r.energy_error);
    EXPECT_GT(mass_ratio, 3.0);  // the axis node is the light one
    EXPECT_GT(loaded_steps, 5);
    // read one step after the force: the face bends and tilts within the step (1e-2 at most with
    // the shape split, where the light axis node rings; 2e-3 with the mass split)
    EXPECT_LT(worst, 0.02);
    EXPECT_GT(sim.state().particles.vz[0], 50.0);  // it came back up
    const Totals end = totals(sim);
    EXPECT_NEAR(end.momentum_z, start.momentum_z, 1e-9 * std::abs(start.momentum_z));
    // On the axis face the shape split rings the light axis node: the ledger then closes to 4.5%
    // only (ParticleBouncesOffAFace's face away from the axis: 0.7%), the mass split to 4e-4.
    if (split == FaceLoadSplit::mass) {
      EXPECT_LT(r.energy_error, 0.01);
    }
  }
}

// A DES ring that reaches the axis turns at its own smallest radius cbrt(m / (4 rho)), where its
// section touches the axis (ParticleStore::axis_radius), as an SPH ring does: speed and axial
// momentum kept. Let through to r = 0 it would be a finite mass on a line; the debris rings of a
// Whipple run stacked there as a rod that drilled the rear wall (docs/solver.md).
TEST(ParticleAxis, DesRingTurnsAtItsOwnAxisRadius) {
  Scene scene = test::blocks_scene("axis", 4.0);
  auto ring = block("ring", 0.5, 0.75, 0.0, 0.25, 1, 1, EosKind::linear, StrengthKind::elastic);
  ring.velocity_r = -200.0;  // 0.625 mm to the axis: there in about 2.8 us, back out by 4 us
  ring.velocity_z = -50.0;
  scene.parts = {ring};
  Simulation sim(scene, {});
  sim.begin();
  const double rho = sim.state().elems.mass[0] / sim.state().elems.volume[0];
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver), {0});
  const ParticleStore& P = sim.state().particles;
  ASSERT_EQ(P.size(), 1);
  const double r_axis = std::cbrt(P.mass[0] / (4.0 * rho));
  EXPECT_DOUBLE_EQ(P.axis_radius[0], r_axis);
  EXPECT_GT(r_axis, 0.1e-3);  // an element of 0.25 mm: about its half size
  double r_min = P.r[0];
  while (sim.step()) r_min = std::min(r_min, P.r[0]);
  EXPECT_GE(r_min, r_axis * (1.0 - 1e-12));
  EXPECT_LT(r_min, r_axis + 200.0 * 2e-8);  // it turned there, within one step's travel
  EXPECT_NEAR(P.vr[0], 200.0, 1e-9);
  EXPECT_NEAR(P.vz[0], -50.0, 1e-9);
}
