#pragma once
// Hexahedral meshes for the 3D formulation (issue 15): the mesh of all parts of a 3D scene before
// it becomes solver state. This first slice meshes boxes (bars, columns, plates of uniform cells);
// the cube-sphere projectile and graded plates come with the 3D scenes.
#include <array>
#include <vector>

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

}  // namespace hvi
