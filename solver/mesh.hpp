#pragma once
// An r–z quadrilateral mesh of all parts of a scene (before it becomes solver state).
#include <array>
#include <vector>

namespace hvi {

struct Mesh {
  // nodes
  std::vector<double> r, z;
  std::vector<int> node_part;
  // quads, counter-clockwise in the (r, z) plane (positive area)
  std::vector<std::array<int, 4>> quads;
  std::vector<int> elem_part;

  int num_nodes() const { return static_cast<int>(r.size()); }
  int num_elems() const { return static_cast<int>(quads.size()); }
};

}  // namespace hvi
