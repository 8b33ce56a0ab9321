// Dormant parts (SPEC §9, issue 4 item 2): a part at rest that nothing approaches is left out of
// the loops. Leaving it out must change nothing: the same run with and without the saving gives
// the same steps, energies and outcome, bit for bit, and the wall wakes only when debris nears it.
#include <gtest/gtest.h>

#include "scene_io.hpp"
#include "solver.hpp"

using namespace hvi;

namespace {

RunResult whipple_run(bool dormant, const std::string& wall_mesh_mm = "") {
  std::vector<std::string> sets = {
      "mesh.size_mm=0.5",           "projectile.diameter_mm=4",
      "projectile.velocity_km_s=7", "time.end_us=30",
      "time.snapshots_us=[]",       "output.pictures=false",
      "output.hdf5=false",          std::string("solver.dormant_parts=") + (dormant ? "true" : "false")};
  if (!wall_mesh_mm.empty()) sets.push_back("rear_wall.mesh_size_mm=" + wall_mesh_mm);
  return run(load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json", sets));
}

// The same run with and without the saving: equal to the bit, and the one without skipped nothing.
void expect_same_run(const RunResult& with, const RunResult& without) {
  ASSERT_EQ(with.status, RunStatus::ok) << with.error;
  ASSERT_EQ(without.status, RunStatus::ok) << without.error;
  EXPECT_EQ(with.steps, without.steps);
  EXPECT_EQ(with.outcome, without.outcome);
  EXPECT_EQ(with.particles, without.particles);
  EXPECT_EQ(with.final_energy.total(), without.final_energy.total());
  EXPECT_EQ(with.final_energy.kinetic, without.final_energy.kinetic);
  EXPECT_EQ(with.energy_error, without.energy_error);
  EXPECT_EQ(without.skipped_element_cycles_fraction, 0.0);
}

}  // namespace

TEST(DormantParts, SkippingTheIdleWallChangesNothing) {
  const RunResult with = whipple_run(true), without = whipple_run(false);
  expect_same_run(with, without);
  // The rear wall is most of the mesh and idle for most of the run: a large share is skipped.
  EXPECT_GT(with.skipped_element_cycles_fraction, 0.3);
}

// A wall meshed coarser than the scene (its own mesh_size_mm) is reached over its own elements'
// size (scene.hpp coarsest_plate_mesh_size), and leaving it out still changes nothing.
TEST(DormantParts, SkippingAWallOnItsOwnCoarserMeshChangesNothing) {
  const RunResult with = whipple_run(true, "1"), without = whipple_run(false, "1");
  expect_same_run(with, without);
  EXPECT_GT(with.skipped_element_cycles_fraction, 0.3);
}

TEST(DormantParts, TheWallWakesWhenDebrisNearsIt) {
  const RunResult r = whipple_run(true);
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  double woken_us = -1;
  for (const std::string& note : r.notes)
    if (note.rfind("rear_wall dormant until t = ", 0) == 0) woken_us = std::stod(note.substr(28));
  ASSERT_GE(woken_us, 0) << "the rear wall never woke";
  // Nothing crosses the 100 mm standoff faster than the projectile's own 7 km/s (14.3 us), and the
  // fastest debris (about 1.1 V, the leading fragments) arrives well before 30 us.
  EXPECT_GT(woken_us, 100.0 / (1.5 * 7.0));
  EXPECT_LT(woken_us, 100.0 / 7.0 + 5.0);
}
