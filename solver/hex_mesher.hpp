#pragma once
// Hexahedral meshes for the 3D formulation (issue 15): the mesh of all parts of a 3D scene before
// it becomes solver state: boxes, quarter cylinders (bars), plates graded away from the impact
// point and spheres without degenerate elements, as the quarter (x >= 0, y >= 0) of a normal
// impact or the half (y >= 0) of an oblique one.
#include <array>
#include <vector>

#include "scene.hpp"

namespace hvi {

struct Mesh3 {
  std::vector<double> x, y, z;
  std::vector<int> node_part;
  std::vector<std::array<int, 8>> hexes;  // node order of hexahedron.hpp (positive volume)
  std::vector<int> elem_part;

  int num_nodes() const { return static_cast<int>(x.size()); }
  int num_elems() const { return static_cast<int>(hexes.size()); }
};

// An axis-aligned box [x0, x1] x [y0, y1] x [z0, z1] (m) of nx x ny x nz equal cells, appended to
// `mesh` as part `part` with its own nodes (parts never share nodes: they meet through contact).
struct BoxSpec {
  std::array<double, 3> lo{}, hi{};
  std::array<int, 3> cells{1, 1, 1};
};
void add_box(Mesh3& mesh, const BoxSpec& box, int part);

// A quarter cylinder about the z axis (x >= 0, y >= 0), radius R, z in [z0, z1], for a quarter
// model of an axisymmetric body: the section is a butterfly (an inner square of n x n cells and
// an outer ring of n layers whose radial lines run from the square's edge to the arc), so no
// element degenerates on the axis; nz layers along z.
struct QuarterCylinderSpec {
  double radius = 0, z0 = 0, z1 = 0;
  int cells = 1;  // n: cells along the inner square's edge and radially in the outer ring
  int cells_z = 1;
};
void add_quarter_cylinder(Mesh3& mesh, const QuarterCylinderSpec& spec, int part);

// Which part of the scene the mesh holds: the quarter x >= 0, y >= 0 (symmetry planes x = 0 and
// y = 0: a normal impact) or the half y >= 0 (the plane y = 0: an impact oblique in the x-z plane).
enum class Symmetry3 { quarter, half };

// A circular plate r <= radius, z in [front_z - thickness, front_z], as the butterfly of
// add_quarter_cylinder with its inner square over the fine zone (cells of spec.size) and its ring
// graded as the axisymmetric plate is (plate_radial_nodes: along the x axis the nodes are the 2D
// plate's); round(thickness / size) layers.
void add_plate_3d(Mesh3& mesh, int part, double thickness, double radius, double front_z, const MeshSpec& spec,
                  double fine_radius, Symmetry3 symmetry);

// A solid sphere centred at (0, 0, center_z), edges about `size`: a cube-sphere (an inner block
// with convex sides inside six shells whose outer nodes lie on the sphere), cut by the symmetry
// planes, which are planes of its mesh.
void add_ball(Mesh3& mesh, int part, double diameter, double center_z, double size, Symmetry3 symmetry);

}  // namespace hvi
