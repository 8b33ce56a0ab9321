#include "hex_mesher.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hvi {

void add_box(Mesh3& mesh, const BoxSpec& box, int part) {
  const int nx = box.cells[0], ny = box.cells[1], nz = box.cells[2];
  if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("box: every direction needs at least one cell");
  for (int k = 0; k < 3; ++k)
    if (!(box.hi[k] > box.lo[k]))
      throw std::invalid_argument("box: upper corner " + std::to_string(k) + " not above lower");
  const int first = mesh.num_nodes();
  auto node = [&](int i, int j, int k) { return first + i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        // the far faces exactly at the upper corner (a plane constraint finds them by value)
        mesh.x.push_back(i == nx ? box.hi[0] : box.lo[0] + (box.hi[0] - box.lo[0]) * i / nx);
        mesh.y.push_back(j == ny ? box.hi[1] : box.lo[1] + (box.hi[1] - box.lo[1]) * j / ny);
        mesh.z.push_back(k == nz ? box.hi[2] : box.lo[2] + (box.hi[2] - box.lo[2]) * k / nz);
        mesh.node_part.push_back(part);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        mesh.hexes.push_back({node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k),
                              node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1),
                              node(i, j + 1, k + 1)});
        mesh.elem_part.push_back(part);
      }
}

namespace {
// A section mesh of quads (counter-clockwise in x, y) extruded along z into hexahedra.
struct Section {
  std::vector<double> x, y;
  std::vector<std::array<int, 4>> quads;
};

void extrude(Mesh3& mesh, const Section& sec, double z0, double z1, int nz, int part) {
  const int first = mesh.num_nodes(), per_layer = static_cast<int>(sec.x.size());
  for (int k = 0; k <= nz; ++k) {
    const double z = k == nz ? z1 : z0 + (z1 - z0) * k / nz;
    for (int i = 0; i < per_layer; ++i) {
      mesh.x.push_back(sec.x[i]);
      mesh.y.push_back(sec.y[i]);
      mesh.z.push_back(z);
      mesh.node_part.push_back(part);
    }
  }
  for (int k = 0; k < nz; ++k)
    for (const auto& q : sec.quads) {
      std::array<int, 8> h;
      for (int i = 0; i < 4; ++i) {
        h[i] = first + k * per_layer + q[i];
        h[i + 4] = first + (k + 1) * per_layer + q[i];
      }
      mesh.hexes.push_back(h);
      mesh.elem_part.push_back(part);
    }
}
}  // namespace

void add_quarter_cylinder(Mesh3& mesh, const QuarterCylinderSpec& spec, int part) {
  const int n = spec.cells;
  if (n < 1 || spec.cells_z < 1) throw std::invalid_argument("quarter cylinder: at least one cell each way");
  if (!(spec.radius > 0.0) || !(spec.z1 > spec.z0)) throw std::invalid_argument("quarter cylinder: empty");
  // The inner square reaches half the radius: its corner sits at 0.5 R sqrt(2) = 0.71 R, so the
  // outer cells stay close to square.
  const double a = 0.5 * spec.radius;
  Section sec;
  auto add = [&](double x, double y) {
    sec.x.push_back(x);
    sec.y.push_back(y);
    return static_cast<int>(sec.x.size()) - 1;
  };
  std::vector<int> inner((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) inner[i + (n + 1) * j] = add(a * i / n, a * j / n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      sec.quads.push_back({inner[i + (n + 1) * j], inner[i + 1 + (n + 1) * j], inner[i + 1 + (n + 1) * (j + 1)],
                           inner[i + (n + 1) * (j + 1)]});
  // The square's outer edge, from (a, 0) up to (a, a) and across to (0, a): 2n segments, each
  // point paired with the arc point at the same fraction of the quarter turn.
  const int m = 2 * n;
  std::vector<int> ring((m + 1) * (n + 1));
  for (int s = 0; s <= m; ++s) {
    const int edge = s <= n ? inner[n + (n + 1) * s] : inner[(m - s) + (n + 1) * n];
    const double theta = 0.5 * std::numbers::pi * s / m;
    // the last line exactly on the plane x = 0, where the symmetry constraint looks for it
    const double xa = s == m ? 0.0 : spec.radius * std::cos(theta), ya = spec.radius * std::sin(theta);
    ring[s] = edge;
    for (int l = 1; l <= n; ++l) {
      const double f = double(l) / n;
      ring[s + (m + 1) * l] = add(sec.x[edge] + f * (xa - sec.x[edge]), sec.y[edge] + f * (ya - sec.y[edge]));
    }
  }
  // Counter-clockwise: outward (l) then along the edge (s) turns anticlockwise about the axis.
  for (int l = 0; l < n; ++l)
    for (int s = 0; s < m; ++s)
      sec.quads.push_back({ring[s + (m + 1) * l], ring[s + (m + 1) * (l + 1)], ring[s + 1 + (m + 1) * (l + 1)],
                           ring[s + 1 + (m + 1) * l]});
  extrude(mesh, sec, spec.z0, spec.z1, spec.cells_z, part);
}

}  // namespace hvi
