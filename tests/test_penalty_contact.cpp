// Node-to-surface penalty contact (solver/penalty_contact.cpp): the incremental spring remembers,
// per slave node, the face it pushes on and the force built up so far. That memory must follow the
// face itself, not its place in the surface list: the list is rebuilt whenever elements convert,
// and a node that kept the force of one face against the penetration of another released energy
// no motion had stored (found in a 1 km/s Whipple campaign run: a 3 km/s kick in one step, the run
// stopped with "contact created energy").
#include <gtest/gtest.h>

#include "penalty_contact.hpp"
#include "scene_io.hpp"
#include "solver.hpp"
#include "stores.hpp"

using namespace hvi;

namespace {

// Part 1: a row of three unit quads, r in [0, 3] mm, z in [-1, 0] mm (top face at z = 0).
// Part 0: one quad above the third, r in [2.2, 2.8] mm, its bottom face `penetration` below z = 0.
struct Blocks {
  NodeStore nodes;
  ElementStore elems;
};

Blocks blocks(double penetration) {
  constexpr double mm = 1e-3;
  Blocks b;
  b.nodes.resize(12);
  for (int i = 0; i < 4; ++i) {
    b.nodes.r[i] = i * mm;
    b.nodes.z[i] = -1 * mm;  // bottom row of the plate
    b.nodes.r[4 + i] = i * mm;
    b.nodes.z[4 + i] = 0.0;  // top row
  }
  const double z0 = -penetration;
  b.nodes.r[8] = 2.2 * mm;
  b.nodes.z[8] = z0;
  b.nodes.r[9] = 2.8 * mm;
  b.nodes.z[9] = z0;
  b.nodes.r[10] = 2.8 * mm;
  b.nodes.z[10] = z0 + 0.6 * mm;
  b.nodes.r[11] = 2.2 * mm;
  b.nodes.z[11] = z0 + 0.6 * mm;
  for (int n = 0; n < 12; ++n) {
    b.nodes.mass[n] = 1e-6;
    b.nodes.part[n] = n < 8 ? 1 : 0;
  }
  b.elems.resize(4);
  for (int e = 0; e < 3; ++e) {  // counter-clockwise in (r, z)
    b.elems.nodes[e] = {e, e + 1, 5 + e, 4 + e};
    b.elems.part[e] = 1;
  }
  b.elems.nodes[3] = {8, 9, 10, 11};
  b.elems.part[3] = 0;
  return b;
}

// The axial contact force on the block's two bottom nodes after one apply().
double block_push(PenaltyContact& contact, NodeStore& nodes, double dt) {
  for (int n = 0; n < nodes.size(); ++n) nodes.fr[n] = nodes.fz[n] = 0.0;
  contact.apply(nodes, dt);
  return nodes.fz_contact[8] + nodes.fz_contact[9];
}

}  // namespace

TEST(PenaltyContact, SpringMemoryFollowsTheFaceWhenSurfacesAreRebuilt) {
  constexpr double dt = 1e-8, step = 1e-7;  // s, and m of penetration per step
  Blocks b = blocks(step);
  // The block moves into the plate at step/dt: the first touch loads the spring by that motion.
  b.nodes.vz[8] = b.nodes.vz[9] = -step / dt;
  PenaltyContact contact(b.nodes, b.elems, 2, 0.4, 0.0, 0.4);
  const double first = block_push(contact, b.nodes, dt);
  ASSERT_GT(first, 0.0);
  // One more step of motion into the same face doubles the spring force (k fixed: same dt, masses).
  b.nodes.z[8] -= step;
  b.nodes.z[9] -= step;
  const double second = block_push(contact, b.nodes, dt);
  EXPECT_NEAR(second / first, 2.0, 1e-9);

  // The plate's first element converts: its faces leave the surface list, so the list index of
  // the face under the block changes, but that face is the same one. Nothing moved, so the spring
  // keeps its force: not reset to a fresh contact, nor loaded by another face's penetration.
  b.elems.alive[0] = 0;
  contact.rebuild_surfaces(b.nodes, b.elems);
  b.nodes.vz[8] = b.nodes.vz[9] = 0.0;
  const double after_rebuild = block_push(contact, b.nodes, dt);
  EXPECT_NEAR(after_rebuild / second, 1.0, 1e-9);
}

// A node exactly on a vertex of the face it pushes lies behind both faces that meet there, to
// round-off equally deep. Which one is "shallowest" is then decided by round-off and can flip from
// step to step; the node must keep the face it touched while that face still holds it. Switching
// at each flip restarted the spring from zero at random nodes of a flat interface meshed alike on
// both sides, and cut a wide confined flyer plate's 2 km/s plateau by 35%
// (test_wave_verification: WideFlyerPlateHugoniotPressure).
TEST(PenaltyContact, NodeOnAVertexKeepsItsFaceWhenTheShallowestFaceFlips) {
  constexpr double dt = 1e-8, step = 1e-7, mm = 1e-3;
  Blocks b = blocks(step);
  // Move the block to r in [2.0, 2.6] mm: its corner node 8 sits on the plate's vertex at r = 2 mm,
  // between plate faces 5-6 (r in [1, 2], under nothing else) and 6-7 (r in [2, 3]).
  b.nodes.r[8] = b.nodes.r[11] = 2.0 * mm;
  b.nodes.r[9] = b.nodes.r[10] = 2.6 * mm;
  // Tilt face 5-6 by 1e-3 rad (its far end 1 um up): node 8 is now shallower behind it, by
  // delta (1 - cos 1e-3), far above round-off.
  b.nodes.z[5] = 1e-6;
  b.nodes.vz[8] = b.nodes.vz[9] = -step / dt;
  PenaltyContact contact(b.nodes, b.elems, 2, 0.4, 0.0, 0.4);
  auto push_on_node_8 = [&] {
    block_push(contact, b.nodes, dt);
    return b.nodes.fz_contact[8];  // its own spring, plus plate node 6's reaction (unchanged here)
  };
  const double first = push_on_node_8();
  ASSERT_GT(first, 0.0);
  // Now face 6-7 is the tilted one: the shallowest face under node 8 flips, and node 8 itself has
  // not moved. (Node 9 on face 6-7 goes deeper; its force is not part of node 8's.)
  b.nodes.z[5] = 0.0;
  b.nodes.z[7] = 1e-6;
  b.nodes.vz[8] = b.nodes.vz[9] = 0.0;
  const double second = push_on_node_8();
  // Node 8's penetration is the same to 5e-7 of itself: so is its force, not half of it.
  EXPECT_NEAR(second / first, 1.0, 1e-5);
}

// solver.contact_carry_angle_deg (issue 12): a node pushing on a flat surface that slides across a
// vertex onto the next face keeps its spring when the two faces' normals are within the angle,
// and restarts it (from zero force, as it does not close any further) when the option is off,
// the default. Restarting drops the force of every node a sliding surface carries over a vertex
// for that step (bench/bench_interface_noise).
TEST(PenaltyContact, ANodeSlidingOntoACoplanarFaceKeepsItsSpringOnlyWhenCarried) {
  constexpr double dt = 1e-8, step = 1e-7, mm = 1e-3;
  for (double carry_deg : {0.0, 30.0}) {
    Blocks b = blocks(step);
    b.nodes.vz[8] = b.nodes.vz[9] = -step / dt;
    PenaltyContact contact(b.nodes, b.elems, 2, 0.4, 0.0, 0.4, carry_deg);
    block_push(contact, b.nodes, dt);
    const double first = b.nodes.fz_contact[8];
    ASSERT_GT(first, 0.0);
    // The block slides 0.4 mm toward the axis: node 8 goes from plate face 6-7 (r in [2, 3] mm)
    // onto face 5-6 (r in [1, 2] mm), flat like it, at the same depth.
    for (int n : {8, 11}) b.nodes.r[n] = 1.8 * mm;
    for (int n : {9, 10}) b.nodes.r[n] = 2.4 * mm;
    b.nodes.vz[8] = b.nodes.vz[9] = 0.0;
    block_push(contact, b.nodes, dt);
    const double second = b.nodes.fz_contact[8];
    if (carry_deg > 0.0) EXPECT_NEAR(second / first, 1.0, 1e-9);
    else EXPECT_NEAR(second / first, 0.0, 1e-9);
  }
}

// The run that exposed it: a 4.66 mm sphere at 1 km/s on the Whipple bumper, a campaign run of
// docs/results. With the face kept by its list index it stopped at 3.5 us after impact with
// "contact created energy" (5 % of the impact energy); the first 8 us now end ok, and the ledger
// balances to well inside the solver's own 5 % bound.
TEST(PenaltyContact, TheWhippleRunThatExposedItEndsOk) {
  const Scene scene = load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json",
                                 {"projectile.diameter_mm=4.6565", "projectile.velocity_km_s=1", "time.end_us=8",
                                  "time.snapshots_us=[]", "output.pictures=false", "output.hdf5=false"});
  const RunResult r = run(scene);
  ASSERT_EQ(r.status, RunStatus::ok) << r.error;
  EXPECT_GT(r.converted_elements, 0);  // surfaces were rebuilt during the run
  EXPECT_LT(r.energy_error, 0.01);
}
