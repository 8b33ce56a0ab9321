// Measurements on a constructed state (docs/measurements.md), where the answer is known by hand:
// the projectile made wholly of particles, a leading group ahead of the rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "measurements.hpp"
#include "scene_io.hpp"
#include "simulation.hpp"

using namespace hvi;

// A massless piece ahead of the rest (a node whose elements have all converted, as in the grazing
// thin-bumper case under a small closing step) neither counts nor ends the sum: the leading half is
// that of the pieces with mass.
TEST(Measurements, LeadingHalfSkipsMasslessPiecesAhead) {
  std::vector<MassPiece> pieces = {{5.0, 0.0, 900.0}, {2.0, 1.0, 100.0}, {1.0, 1.0, 60.0}, {0.0, 2.0, 20.0}};
  EXPECT_DOUBLE_EQ(leading_half_velocity(pieces, 4.0), 80.0);  // (1 x 100 + 1 x 60) / 2
}

TEST(Measurements, ResidualIsTheLeadingHalfComTheCentreOfMassFrontTheLeadingMaterial) {
  const Scene scene =
      load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/piekutowski/4-1360.json",
                 {"mesh.size_mm=1", "time.snapshots_us=[]", "output.hdf5=false", "output.pictures=false"});
  Simulation sim(scene, {});
  const int projectile = 0;
  ASSERT_EQ(scene.parts[projectile].name, "projectile");
  std::vector<int> all;
  for (int e = 0; e < sim.state().elems.size(); ++e)
    if (sim.state().elems.part[e] == projectile) all.push_back(e);
  convert_elements(sim.state(), ConversionParams::from(sim.scene().solver),
                   all);  // every projectile element is now a particle; its nodes carry nothing
  ParticleStore& P = sim.state().particles;
  ASSERT_GT(P.size(), 20);
  const double v = std::abs(scene.parts[projectile].velocity_z);
  double total = 0;
  for (int i = 0; i < P.size(); ++i) total += P.mass[i];
  // A leading group of at least 5% of the mass (more than the 2% ahead of the cloud front) 10 mm
  // ahead of the rest, moving at the impact speed; the rest at half of it.
  double lead = 0;
  for (int i = 0; i < P.size(); ++i) {
    const bool leading = lead < 0.05 * total;
    if (leading) lead += P.mass[i];
    P.z[i] = leading ? -10e-3 : 0.0;
    P.vz[i] = leading ? -v : -0.5 * v;
    P.vr[i] = 0.0;
  }
  const double f = lead / total;
  ASSERT_GE(f, 0.05);
  ASSERT_LT(f, 0.5);
  const Measurements m = measure(sim.scene(), sim.state());
  ASSERT_TRUE(m.residual_velocity_pct && m.com_velocity_pct && m.front_velocity_pct);
  EXPECT_NEAR(*m.com_velocity_pct, 100.0 * f + 50.0 * (1.0 - f), 1e-9);  // centre of mass
  // SPEC §4: the leading half of the mass, the group f at the impact speed and 0.5 - f of the rest.
  EXPECT_NEAR(*m.residual_velocity_pct, (100.0 * f + 50.0 * (0.5 - f)) / 0.5, 1e-9);
  EXPECT_NEAR(*m.front_velocity_pct, 100.0, 1e-9);  // the leading group only
  EXPECT_NEAR(*m.converted_pct, 100.0, 1e-9);
}
