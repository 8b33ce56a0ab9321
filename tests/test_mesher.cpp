// Mesher: geometry (mass, volume), element quality and connectivity of the generated parts.
#include "mesher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace hvi {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDensity = 2703.0;  // AA6061-T6, kg/m^3 (SPEC §2); the mass check scales with it
constexpr double kProjectileDiameter = 9.53e-3;  // Piekutowski series (SPEC §3)

struct Quality {
  double min_area = 1e300;
  double min_angle_deg = 180, max_angle_deg = 0;
  double max_aspect = 0;  // longest edge / shortest edge
  double min_edge = 1e300, max_edge = 0;
};

Quality quality(const Mesh& mesh, int part) {
  Quality q;
  for (int e = 0; e < mesh.num_elems(); ++e) {
    if (mesh.elem_part[e] != part) continue;
    q.min_area = std::min(q.min_area, quad_area(mesh, e));
    const auto& nodes = mesh.quads[e];
    double shortest = 1e300, longest = 0;
    for (int k = 0; k < 4; ++k) {
      const int a = nodes[(k + 3) % 4], b = nodes[k], c = nodes[(k + 1) % 4];
      const double ur = mesh.r[a] - mesh.r[b], uz = mesh.z[a] - mesh.z[b];
      const double vr = mesh.r[c] - mesh.r[b], vz = mesh.z[c] - mesh.z[b];
      // Interior angle at b of a counter-clockwise quad: from edge b->c round to edge b->a.
      double angle = std::atan2(vr * uz - vz * ur, vr * ur + vz * uz) * 180.0 / kPi;
      if (angle < 0) angle += 360.0;
      q.min_angle_deg = std::min(q.min_angle_deg, angle);
      q.max_angle_deg = std::max(q.max_angle_deg, angle);
      const double edge = std::hypot(vr, vz);
      shortest = std::min(shortest, edge);
      longest = std::max(longest, edge);
    }
    q.max_aspect = std::max(q.max_aspect, longest / shortest);
    q.min_edge = std::min(q.min_edge, shortest);
    q.max_edge = std::max(q.max_edge, longest);
  }
  return q;
}

// Pairs of distinct nodes of one part closer than tol (sorted sweep in r: O(N log N) for the usual
// case). A structured mesh that forgot to share a seam shows up here.
int close_node_pairs(const Mesh& mesh, int part, double tol) {
  std::vector<int> ids;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    if (mesh.node_part[i] == part) ids.push_back(i);
  }
  std::sort(ids.begin(), ids.end(), [&](int a, int b) { return mesh.r[a] < mesh.r[b]; });
  int pairs = 0;
  for (std::size_t a = 0; a < ids.size(); ++a) {
    for (std::size_t b = a + 1; b < ids.size() && mesh.r[ids[b]] - mesh.r[ids[a]] < tol; ++b) {
      if (std::hypot(mesh.r[ids[b]] - mesh.r[ids[a]], mesh.z[ids[b]] - mesh.z[ids[a]]) < tol) ++pairs;
    }
  }
  return pairs;
}

// Every node is used by a quad of its own part, and every quad uses nodes of its own part only.
void expect_connectivity(const Mesh& mesh) {
  std::vector<int> uses(mesh.num_nodes(), 0);
  for (int e = 0; e < mesh.num_elems(); ++e) {
    for (int n : mesh.quads[e]) {
      ASSERT_GE(n, 0);
      ASSERT_LT(n, mesh.num_nodes());
      EXPECT_EQ(mesh.node_part[n], mesh.elem_part[e]) << "quad " << e << " uses a node of another part";
      ++uses[n];
    }
  }
  EXPECT_EQ(std::count(uses.begin(), uses.end(), 0), 0) << "unused nodes";
}

// Axis nodes (r within round-off of 0) must sit exactly on it: a ring of r = 1e-19 has a mass.
void expect_axis_exact(const Mesh& mesh, double size, int& axis_nodes) {
  axis_nodes = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    EXPECT_GE(mesh.r[i], 0.0);
    if (mesh.r[i] < 1e-6 * size) {
      EXPECT_EQ(mesh.r[i], 0.0) << "node " << i << " is off the axis by " << mesh.r[i];
      ++axis_nodes;
    }
  }
}

double sphere_mass_error(double diameter, double size, Mesh* out = nullptr) {
  Mesh mesh;
  add_sphere(mesh, 0, diameter, 0.01, size);
  const double exact = kPi / 6.0 * kDensity * std::pow(diameter, 3);
  const double meshed = kDensity * part_volume(mesh, 0);
  if (out) *out = std::move(mesh);
  return meshed / exact - 1.0;
}

// Mass of the meshed sphere against (π/6) ρ D³. The outer nodes lie on the circle, so what remains
// is the chord error of the 4n arc segments of Δφ = π / (4n) ≈ size / R: each chord cuts off a
// segment of area R² Δφ³ / 12 at radius R sin θ, so ΔV / V = -(2π R³ Δφ² / 6) / (4π R³ / 3) = -Δφ² / 4
// (-0.07 % at 0.25 mm, -0.3 % at 0.5 mm). 0.5 % is the acceptance bound; the formula is held to 3 %.
TEST(Mesher, SphereMassAtPaperSizes) {
  for (double size : {0.25e-3, 0.5e-3}) {
    Mesh mesh;
    const double err = sphere_mass_error(kProjectileDiameter, size, &mesh);
    std::printf("sphere D = 9.53 mm, size = %.2f mm: %d elements, %d nodes, mass error %+.4f %%\n", size * 1e3,
                mesh.num_elems(), mesh.num_nodes(), 100 * err);
    RecordProperty("mass_error_pct_size_" + std::to_string(static_cast<int>(std::lround(size * 1e5))),
                   std::to_string(100 * err));
    EXPECT_LT(std::abs(err), 5e-3);
    const int n = static_cast<int>(std::lround(kPi * 0.5 * kProjectileDiameter / (4 * size)));
    const double dphi = kPi / (4 * n);
    EXPECT_NEAR(err / (-dphi * dphi / 4), 1.0, 0.03);
  }
}

// The chord error falls as size² (second-order geometry): halving the size quarters it, ±20 %
// (the arc's segment count is rounded: 7 and 15 here, so the exact ratio is (15/7)² = 4.6).
TEST(Mesher, SphereMassErrorIsSecondOrder) {
  const double coarse = sphere_mass_error(kProjectileDiameter, 0.5e-3);
  const double fine = sphere_mass_error(kProjectileDiameter, 0.25e-3);
  EXPECT_NEAR(coarse / fine, 4.0, 0.8);
}

// Quality over a range of resolutions, from a few elements across the radius to ~100k elements:
// convex (all angles < 180°), min angle > 30°, edge aspect < 3, edge lengths about `size`.
TEST(Mesher, SphereQuality) {
  for (double d_over_h : {4.0, 6.0, 10.0, 19.06, 38.12, 80.0, 160.0, 400.0}) {
    const double size = kProjectileDiameter / d_over_h;
    Mesh mesh;
    add_sphere(mesh, 0, kProjectileDiameter, 0.0, size);
    const Quality q = quality(mesh, 0);
    SCOPED_TRACE("D/size = " + std::to_string(d_over_h));
    std::printf("D/size %6.1f: %6d elems, angles [%.1f, %.1f] deg, aspect %.2f, edges [%.2f, %.2f] size\n", d_over_h,
                mesh.num_elems(), q.min_angle_deg, q.max_angle_deg, q.max_aspect, q.min_edge / size, q.max_edge / size);
    EXPECT_GT(q.min_area, 0.0);
    EXPECT_GT(q.min_angle_deg, 30.0);
    EXPECT_LT(q.max_angle_deg, 180.0 - 30.0);
    EXPECT_LT(q.max_aspect, 3.0);
    // The explicit time step follows the shortest edge; the coarsest sets the resolution.
    EXPECT_GT(q.min_edge, 0.4 * size);
    EXPECT_LT(q.max_edge, 1.5 * size);
  }
}

TEST(Mesher, SphereConnectivityAndAxis) {
  for (double size : {kProjectileDiameter / 4, 0.5e-3, 0.25e-3}) {
    // After another part, so that node numbering has to be offset.
    Mesh mesh;
    add_block(mesh, 0, 1e-3, 2e-3, -0.01, -0.005, 3, 4);
    const int first = mesh.num_nodes();
    add_sphere(mesh, 1, kProjectileDiameter, 0.02, size);
    expect_connectivity(mesh);
    EXPECT_EQ(close_node_pairs(mesh, 1, 1e-3 * size), 0);
    int axis_nodes = 0;
    expect_axis_exact(mesh, size, axis_nodes);
    // The axis runs the full diameter: about D / size nodes (block side plus two O-grid lines).
    EXPECT_GT(axis_nodes, 0.6 * kProjectileDiameter / size);
    double zmin = 1e300, zmax = -1e300, rmax = 0;
    for (int i = first; i < mesh.num_nodes(); ++i) {
      zmin = std::min(zmin, mesh.z[i]);
      zmax = std::max(zmax, mesh.z[i]);
      rmax = std::max(rmax, mesh.r[i]);
    }
    const double radius = 0.5 * kProjectileDiameter;
    EXPECT_NEAR(zmax, 0.02 + radius, 1e-12);
    EXPECT_NEAR(zmin, 0.02 - radius, 1e-12);
    EXPECT_NEAR(rmax, radius, 1e-12);
    // Boundary nodes are on the circle: none outside it.
    for (int i = first; i < mesh.num_nodes(); ++i) {
      EXPECT_LE(std::hypot(mesh.r[i], mesh.z[i] - 0.02), radius * (1 + 1e-12));
    }
  }
}

// Element count ~ half-disc area / size² = (π/8)(D/size)²; doubling D/size gives 4x, ±10 %.
TEST(Mesher, SphereCountScalesWithResolutionSquared) {
  auto count = [](double d_over_h) {
    Mesh mesh;
    add_sphere(mesh, 0, kProjectileDiameter, 0.0, kProjectileDiameter / d_over_h);
    return static_cast<double>(mesh.num_elems());
  };
  for (double d_over_h : {20.0, 40.0, 80.0}) {
    const double ratio = count(2 * d_over_h) / count(d_over_h);
    EXPECT_NEAR(ratio, 4.0, 0.4) << "D/size = " << d_over_h;
    // About 1.5 elements per size² of the half disc: the block's cells are (4 x 0.56 / π)² ≈ 0.5 size²
    // (its side is shorter than the arc it faces), the O-grid's about 0.8 size².
    const double per_area = count(d_over_h) / (kPi / 8 * d_over_h * d_over_h);
    EXPECT_GT(per_area, 1.2);
    EXPECT_LT(per_area, 1.8);
  }
}

// Piekutowski 4-1283: t = 0.968 mm, R = 40 mm, size 0.25 mm, fine zone 1.5 D.
TEST(Mesher, PlateGradedWidthsAndExactVolume) {
  MeshSpec spec;  // size 0.25 mm, growth 1.08, max 2 mm
  const double t = 0.968e-3, radius = 40e-3, front = 0.0;
  const double fine_radius = 1.5 * kProjectileDiameter;
  Mesh mesh;
  add_plate(mesh, 0, t, radius, front, spec, fine_radius);
  const std::vector<double> rn = plate_radial_nodes(radius, spec.size, fine_radius, spec.growth, spec.max_size);
  const int cols = static_cast<int>(rn.size()) - 1;
  const int rows = static_cast<int>(std::lround(t / spec.size));  // 4 layers of 0.242 mm
  std::printf("plate t = 0.968 mm, R = 40 mm, size 0.25 mm: %d x %d = %d elements, %d nodes\n", cols, rows,
              mesh.num_elems(), mesh.num_nodes());
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(mesh.num_elems(), cols * rows);
  EXPECT_EQ(mesh.num_nodes(), (cols + 1) * (rows + 1));

  // Volume: straight-sided rings, so ∫ r dA is exact: π R² t to round-off.
  EXPECT_NEAR(part_volume(mesh, 0) / (kPi * radius * radius * t), 1.0, 1e-9);

  ASSERT_EQ(rn.front(), 0.0);
  ASSERT_EQ(rn.back(), radius);
  EXPECT_NEAR(rn[1] - rn[0], spec.size, 1e-15);
  int fine_cells = 0;
  for (int k = 0; k < cols; ++k) {
    const double w = rn[k + 1] - rn[k];
    EXPECT_GT(w, 0.0);
    EXPECT_LE(w, spec.max_size * (1 + 1e-9));
    if (k > 0) {
      const double ratio = w / (rn[k] - rn[k - 1]);
      EXPECT_GE(ratio, 1.0 - 1e-9) << "width shrinks at cell " << k;
      EXPECT_LE(ratio, spec.growth * (1 + 1e-9)) << "cell " << k;
    }
    if (std::abs(w - spec.size) < 1e-12) ++fine_cells;
  }
  // Fine zone: uniform cells of exactly `size` out to fine_radius, to within one cell.
  EXPECT_NEAR(fine_cells * spec.size, fine_radius, spec.size);
  for (int k = 0; k < fine_cells; ++k) EXPECT_NEAR(rn[k], k * spec.size, 1e-15);
  // The graded zone reaches max_size before the edge of this 40 mm plate.
  EXPECT_NEAR(rn[cols] - rn[cols - 1], spec.max_size, 0.1 * spec.max_size);

  int axis_nodes = 0;
  expect_axis_exact(mesh, spec.size, axis_nodes);
  EXPECT_EQ(axis_nodes, rows + 1);
  expect_connectivity(mesh);
  const Quality q = quality(mesh, 0);
  EXPECT_GT(q.min_area, 0.0);
  EXPECT_NEAR(q.min_angle_deg, 90.0, 1e-9);
}

// Grading holds over awkward radii too: the last cell meets the edge without a sliver.
TEST(Mesher, PlateGradingOverManyRadii) {
  MeshSpec spec;
  for (double radius = 2e-3; radius < 90e-3; radius *= 1.0373) {
    for (double fine_radius : {1e-3, 5e-3, 14.295e-3}) {
      const std::vector<double> rn = plate_radial_nodes(radius, spec.size, fine_radius, spec.growth, spec.max_size);
      SCOPED_TRACE("radius " + std::to_string(radius) + " fine " + std::to_string(fine_radius));
      ASSERT_GE(rn.size(), 2u);
      EXPECT_EQ(rn.back(), radius);
      const bool graded = fine_radius < radius - spec.size;
      if (graded) {
        EXPECT_NEAR(rn[1], spec.size, 1e-15);
      }
      for (std::size_t k = 1; k + 1 < rn.size(); ++k) {
        const double ratio = (rn[k + 1] - rn[k]) / (rn[k] - rn[k - 1]);
        if (graded) {
          EXPECT_GE(ratio, 1.0 - 1e-9);
          EXPECT_LE(ratio, spec.growth * (1 + 1e-9));
        }
      }
      // No sliver: graded cells are never narrower than size; an all-fine plate rounds its uniform
      // count, so its cells are within a factor 1 ± 1/(2 count) of size (2/3 at worst, count = 1).
      for (std::size_t k = 0; k + 1 < rn.size(); ++k) {
        EXPECT_GE(rn[k + 1] - rn[k], (graded ? 1 - 1e-9 : 2.0 / 3.0) * spec.size);
      }
    }
  }
}

TEST(Mesher, BlockCounts) {
  Mesh mesh;
  add_block(mesh, 0, 0.0, 10e-3, -1e-3, 1e-3, 40, 8);
  EXPECT_EQ(mesh.num_elems(), 40 * 8);
  EXPECT_EQ(mesh.num_nodes(), 41 * 9);
  EXPECT_NEAR(part_volume(mesh, 0), kPi * 1e-4 * 2e-3, 1e-9 * kPi * 1e-4 * 2e-3);
  expect_connectivity(mesh);
  const Quality q = quality(mesh, 0);
  EXPECT_NEAR(q.min_area, 10e-3 / 40 * 2e-3 / 8, 1e-15);
  // A block off the axis (a ring): its volume is π (r_max² - r_min²) h.
  Mesh ring;
  add_block(ring, 0, 2e-3, 3e-3, 0.0, 1e-3, 4, 4);
  EXPECT_NEAR(part_volume(ring, 0), kPi * (9e-6 - 4e-6) * 1e-3, 1e-9 * kPi * 5e-9);
}

// A scene: parts keep their order and own their nodes; the plate's fine zone defaults to 1.5 D.
TEST(Mesher, BuildMeshFromScene) {
  Scene scene;
  PartSpec sphere;
  sphere.shape = Shape::sphere;
  sphere.diameter = kProjectileDiameter;
  sphere.center_z = 0.5 * kProjectileDiameter + 0.05e-3;
  PartSpec plate;
  plate.shape = Shape::plate;
  plate.thickness = 0.968e-3;
  plate.radius = 40e-3;
  plate.front_z = 0.0;
  PartSpec block;
  block.shape = Shape::block;
  block.r_min = 0;
  block.r_max = 5e-3;
  block.z_min = -20e-3;
  block.z_max = -10e-3;
  block.cells_r = 5;
  block.cells_z = 10;
  scene.parts = {sphere, plate, block};

  const Mesh mesh = build_mesh(scene);
  Mesh expected;
  add_sphere(expected, 0, sphere.diameter, sphere.center_z, scene.mesh.size);
  const int sphere_elems = expected.num_elems(), sphere_nodes = expected.num_nodes();
  add_plate(expected, 1, plate.thickness, plate.radius, plate.front_z, scene.mesh, 1.5 * kProjectileDiameter);
  add_block(expected, 2, 0, 5e-3, -20e-3, -10e-3, 5, 10);
  ASSERT_EQ(mesh.num_elems(), expected.num_elems());
  ASSERT_EQ(mesh.num_nodes(), expected.num_nodes());
  EXPECT_EQ(mesh.quads, expected.quads);
  EXPECT_EQ(mesh.r, expected.r);
  EXPECT_EQ(mesh.z, expected.z);
  EXPECT_EQ(mesh.elem_part[sphere_elems], 1);
  EXPECT_EQ(mesh.node_part[sphere_nodes], 1);
  EXPECT_EQ(mesh.elem_part.back(), 2);
  EXPECT_EQ(std::count(mesh.elem_part.begin(), mesh.elem_part.end(), 2), 50);
  expect_connectivity(mesh);
  // The sphere sits above the plate's front face, the gap left open.
  double sphere_zmin = 1e300;
  for (int i = 0; i < sphere_nodes; ++i) sphere_zmin = std::min(sphere_zmin, mesh.z[i]);
  EXPECT_NEAR(sphere_zmin, 0.05e-3, 1e-12);
}

// mesh.projectile_size meshes the sphere alone; the plate keeps mesh.size (a campaign's one shield
// mesh for every diameter, campaign/mesh_rule.hpp).
TEST(Mesher, ProjectileSizeMeshesOnlyTheSphere) {
  Scene scene;
  PartSpec sphere;
  sphere.shape = Shape::sphere;
  sphere.diameter = kProjectileDiameter;
  sphere.center_z = 0.5 * kProjectileDiameter + 0.05e-3;
  PartSpec plate;
  plate.shape = Shape::plate;
  plate.thickness = 0.968e-3;
  plate.radius = 20e-3;
  plate.front_z = 0.0;
  scene.parts = {sphere, plate};
  scene.mesh.size = 0.5e-3;
  scene.mesh.projectile_size = 0.25e-3;

  const Mesh mesh = build_mesh(scene);
  Mesh fine_sphere, plate_alone;
  add_sphere(fine_sphere, 0, sphere.diameter, sphere.center_z, scene.mesh.projectile_size);
  add_plate(plate_alone, 1, plate.thickness, plate.radius, plate.front_z, scene.mesh, 1.5 * kProjectileDiameter);
  EXPECT_EQ(std::count(mesh.elem_part.begin(), mesh.elem_part.end(), 0), fine_sphere.num_elems());
  EXPECT_EQ(std::count(mesh.elem_part.begin(), mesh.elem_part.end(), 1), plate_alone.num_elems());
  // 0 (the default) is the plates' size.
  scene.mesh.projectile_size = 0;
  Mesh coarse_sphere;
  add_sphere(coarse_sphere, 0, sphere.diameter, sphere.center_z, scene.mesh.size);
  const Mesh same = build_mesh(scene);
  EXPECT_EQ(std::count(same.elem_part.begin(), same.elem_part.end(), 0), coarse_sphere.num_elems());
  EXPECT_LT(coarse_sphere.num_elems(), fine_sphere.num_elems());
}

// A plate's own mesh_size meshes that plate alone; the other plate keeps mesh.size, and the
// plate's coarsest width is never below its own size.
TEST(Mesher, PlateMeshSizeMeshesOnlyThatPlate) {
  Scene scene;
  PartSpec bumper;
  bumper.shape = Shape::plate;
  bumper.thickness = 0.8e-3;
  bumper.radius = 20e-3;
  bumper.front_z = 0.0;
  PartSpec wall = bumper;
  wall.thickness = 3.2e-3;
  wall.front_z = -100e-3;
  wall.mesh_size = 0.125e-3;
  scene.parts = {bumper, wall};
  scene.mesh.size = 0.25e-3;

  const Mesh mesh = build_mesh(scene);
  MeshSpec fine = scene.mesh;
  fine.size = 0.125e-3;
  Mesh bumper_alone, wall_alone;
  add_plate(bumper_alone, 0, bumper.thickness, bumper.radius, bumper.front_z, scene.mesh, bumper.radius);
  add_plate(wall_alone, 1, wall.thickness, wall.radius, wall.front_z, fine, wall.radius);
  EXPECT_EQ(std::count(mesh.elem_part.begin(), mesh.elem_part.end(), 0), bumper_alone.num_elems());
  EXPECT_EQ(std::count(mesh.elem_part.begin(), mesh.elem_part.end(), 1), wall_alone.num_elems());
  EXPECT_EQ(wall_alone.num_elems(), 160 * 26);  // 20 mm / 0.125 mm across, 3.2 mm / 0.125 mm through
  EXPECT_EQ(plate_mesh_spec(scene.mesh, bumper).size, scene.mesh.size);  // 0: the scene's size
  wall.mesh_size = 5e-3;  // coarser than max_size (2 mm)
  EXPECT_EQ(plate_mesh_spec(scene.mesh, wall).max_size, 5e-3);
}

// ~100k-element meshes are built in milliseconds (the mesher is never the bottleneck of a run).
TEST(Mesher, LargeMeshIsFast) {
  const double size = kProjectileDiameter / 400;  // ~94k elements
  const auto start = std::chrono::steady_clock::now();
  Mesh mesh;
  add_sphere(mesh, 0, kProjectileDiameter, 0.0, size);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("sphere D/size = 400: %d elements in %.2f ms\n", mesh.num_elems(), ms);
  EXPECT_GT(mesh.num_elems(), 80000);
  EXPECT_LT(ms, 200.0);  // generous for a loaded CI machine; ~ a few ms on an idle core
}

}  // namespace
}  // namespace hvi
