// Momentum budget (issue 3: where the projectile's momentum goes). Axial momentum is changed only
// by contact between parts (element stress and hourglass forces sum to zero axially inside a part;
// conversion moves momentum from nodes to particles of the same part), so for a free part the
// impulses booked by contact kind must account for its whole change, to round-off, and each kind
// must be equal and opposite between the parts (Newton's third law per contact pair).
#include <gtest/gtest.h>

#include <cmath>

#include "scene_io.hpp"
#include "solver.hpp"

using namespace hvi;

namespace {

// A Piekutowski shot on a coarse mesh, the plate free (a held edge takes up impulse: that is the
// target's "unaccounted" term, which the test would otherwise have to predict), long enough for every kind of contact to act: elements on
// elements, then particles (the projectile converts) on faces and on particles.
RunResult free_plate_shot() {
  const Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/piekutowski/4-1352.json",
                                 {"mesh.size_mm=0.5", "time.end_us=4", "time.snapshots_us=[]", "output.hdf5=false",
                                  "output.pictures=false", "target.fix_outer_edge=false"});
  return run(scene);
}

const PartMomentumBudget& part(const RunResult& r, const std::string& name) {
  for (const auto& b : r.momentum_budget)
    if (b.part == name) return b;
  throw std::runtime_error("no budget for part " + name);
}

}  // namespace

TEST(MomentumBudget, ContactImpulsesAccountForEveryPartsChange) {
  const RunResult r = free_plate_shot();
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  ASSERT_GT(r.particles, 100);
  const PartMomentumBudget& p = part(r, "projectile");
  const PartMomentumBudget& t = part(r, "target");
  const double scale = std::abs(p.initial);
  ASSERT_GT(scale, 0.0);
  // All three kinds acted on the projectile, and it lost momentum (it decelerates).
  EXPECT_GT(p.solid_contact, 0.01 * scale);
  EXPECT_GT(std::abs(p.particle_face), 1e-4 * scale);
  EXPECT_GT(std::abs(p.particle_particle), 1e-4 * scale);
  EXPECT_LT(std::abs(p.final), std::abs(p.initial));
  // Closure: nothing else changes a free part's axial momentum.
  EXPECT_LT(std::abs(p.unaccounted()), 1e-10 * scale);
  EXPECT_LT(std::abs(t.unaccounted()), 1e-10 * scale);
  // Third law, kind by kind.
  EXPECT_LT(std::abs(p.solid_contact + t.solid_contact), 1e-12 * scale);
  EXPECT_LT(std::abs(p.particle_face + t.particle_face), 1e-12 * scale);
  EXPECT_LT(std::abs(p.particle_particle + t.particle_particle), 1e-12 * scale);
  // The residual velocity is the same figure seen from the projectile's centre of mass.
  ASSERT_TRUE(r.measurements.com_velocity_pct.has_value());
  EXPECT_NEAR(*r.measurements.com_velocity_pct, 100.0 * p.final / p.initial, 1e-9);
}
