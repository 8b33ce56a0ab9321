// Meshing of scene parts (SPEC §3). Structured generators only: every quad is built from an (i, j)
// grid of nodes, so the work is one pass over the nodes and one over the quads.
#include "mesher.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "part_mesh_rules.hpp"

namespace hvi {

namespace {

// Butterfly layout of the half disc (quality checked in tests/test_mesher.cpp): the central
// half block spans r in [0, a], z in [-a, a] with a = kBlockHalfSide R, its three outer sides pushed
// a fraction kSideBulge of the way towards the circle of radius a√2 through its corners. The bulge
// opens the O-grid's corner angles (135° for a flat square) and evens out the layer's thickness.
constexpr double kBlockHalfSide = 0.56;
constexpr double kSideBulge = 0.35;

struct Point {
  double r, z;
};

Point lerp(Point a, Point b, double t) { return {a.r + t * (b.r - a.r), a.z + t * (b.z - a.z)}; }

int add_node(Mesh& mesh, int part, double r, double z) {
  mesh.r.push_back(r);
  mesh.z.push_back(z);
  mesh.node_part.push_back(part);
  return mesh.num_nodes() - 1;
}

void add_quad(Mesh& mesh, int part, int a, int b, int c, int d) {
  mesh.quads.push_back({a, b, c, d});
  mesh.elem_part.push_back(part);
}

void reserve(Mesh& mesh, int extra_nodes, int extra_elems) {
  mesh.r.reserve(mesh.r.size() + extra_nodes);
  mesh.z.reserve(mesh.z.size() + extra_nodes);
  mesh.node_part.reserve(mesh.node_part.size() + extra_nodes);
  mesh.quads.reserve(mesh.quads.size() + extra_elems);
  mesh.elem_part.reserve(mesh.elem_part.size() + extra_elems);
}

// Structured quads over a (cols + 1) x (rows + 1) node grid numbered first + i + j (cols + 1),
// i along r and j along z, so (i, j) -> (i+1, j) -> (i+1, j+1) -> (i, j+1) is counter-clockwise.
void add_grid_quads(Mesh& mesh, int part, int first, int cols, int rows) {
  const int stride = cols + 1;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const int n0 = first + i + j * stride;
      add_quad(mesh, part, n0, n0 + 1, n0 + 1 + stride, n0 + stride);
    }
  }
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("mesher: " + what);
}

// Sum of the first `count` graded widths size q, size q^2, ... each capped at max_size.
double graded_length(int count, double size, double q, double max_size) {
  double sum = 0, w = size;
  for (int k = 0; k < count; ++k) {
    w *= q;
    sum += std::min(w, max_size);
  }
  return sum;
}

}  // namespace

double quad_area(const std::array<double, 4>& r, const std::array<double, 4>& z) {
  // Shoelace over the diagonals: A = ((r2 - r0)(z3 - z1) - (r3 - r1)(z2 - z0)) / 2.
  return 0.5 * ((r[2] - r[0]) * (z[3] - z[1]) - (r[3] - r[1]) * (z[2] - z[0]));
}

double quad_ring_volume(const std::array<double, 4>& r, const std::array<double, 4>& z) {
  // ∫ r dA = (1/6) Σ (r_k + r_k+1)(r_k z_k+1 - r_k+1 z_k), Green's theorem on a polygon.
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const int l = (k + 1) % 4;
    sum += (r[k] + r[l]) * (r[k] * z[l] - r[l] * z[k]);
  }
  return sum / 6.0;
}

namespace {
void corners(const Mesh& mesh, int elem, std::array<double, 4>& r, std::array<double, 4>& z) {
  for (int k = 0; k < 4; ++k) {
    r[k] = mesh.r[mesh.quads[elem][k]];
    z[k] = mesh.z[mesh.quads[elem][k]];
  }
}
}  // namespace

double quad_area(const Mesh& mesh, int elem) {
  std::array<double, 4> r, z;
  corners(mesh, elem, r, z);
  return quad_area(r, z);
}

double quad_ring_volume(const Mesh& mesh, int elem) {
  std::array<double, 4> r, z;
  corners(mesh, elem, r, z);
  return quad_ring_volume(r, z);
}

double part_volume(const Mesh& mesh, int part) {
  double sum = 0;
  for (int e = 0; e < mesh.num_elems(); ++e) {
    if (mesh.elem_part[e] == part) sum += quad_ring_volume(mesh, e);
  }
  return 2.0 * std::numbers::pi * sum;
}

void add_sphere(Mesh& mesh, int part, double diameter, double center_z, double size) {
  require(diameter > 0 && size > 0, "sphere needs diameter > 0 and size > 0");
  const double pi = std::numbers::pi;
  const double radius = 0.5 * diameter;

  // n block cells along r (2n along z), so 4n segments on the arc: arc spacing π R / (4 n) ≈ size.
  const int n = std::max(2, static_cast<int>(std::lround(pi * radius / (4.0 * size))));
  const int nb = 4 * n;  // boundary segments of the block = arc segments
  const double a = kBlockHalfSide * radius;

  // Boundary index i = 0 .. 4n runs clockwise from the top of the axis: block top side (i <= n),
  // right side (n..3n), bottom side (3n..4n). The arc point of index i is at angle φ_i.
  std::vector<Point> inner(nb + 1), outer(nb + 1);
  for (int i = 0; i <= nb; ++i) {
    const double phi = 0.5 * pi - i * pi / nb;
    Point square;
    if (i <= n) {
      square = {a * i / n, a};
    } else if (i <= 3 * n) {
      square = {a, a - a * (i - n) / n};
    } else {
      square = {a * (nb - i) / n, -a};
    }
    const Point circle{std::sqrt(2.0) * a * std::cos(phi), std::sqrt(2.0) * a * std::sin(phi)};
    inner[i] = lerp(square, circle, kSideBulge);
    outer[i] = {radius * std::cos(phi), radius * std::sin(phi)};
  }
  // Exact axis and corner positions (cos(π/2) is not exactly 0).
  inner[0].r = inner[nb].r = outer[0].r = outer[nb].r = 0.0;
  inner[n] = {a, a};
  inner[3 * n] = {a, -a};

  // O-grid layers: widths grow linearly from the block's boundary spacing to the arc spacing so
  // that the cells stay close to square across the layer; m layers of mean width ≈ both spacings.
  double inner_length = 0, thickness = 0;
  for (int i = 0; i < nb; ++i) inner_length += std::hypot(inner[i + 1].r - inner[i].r, inner[i + 1].z - inner[i].z);
  for (int i = 0; i <= nb; ++i) thickness += std::hypot(outer[i].r - inner[i].r, outer[i].z - inner[i].z);
  thickness /= (nb + 1);
  const double spacing_in = inner_length / nb;
  const double spacing_out = pi * radius / nb;
  const int m = std::max(1, static_cast<int>(std::lround(thickness / (0.5 * (spacing_in + spacing_out)))));
  std::vector<double> layer(m + 1, 0.0);
  for (int j = 0; j < m; ++j) layer[j + 1] = layer[j] + spacing_in + (spacing_out - spacing_in) * (j + 0.5) / m;
  for (int j = 1; j < m; ++j) layer[j] /= layer[m];
  layer[m] = 1.0;

  const int block_nodes = (n + 1) * (2 * n + 1);
  reserve(mesh, block_nodes + (nb + 1) * m, 2 * n * n + nb * m);

  // Central half block: transfinite (Coons) interpolation of its four sides over the index grid
  // (u along r, v along z); its left side is the axis, straight and exactly at r = 0.
  const int first = mesh.num_nodes();
  auto side_bottom = [&](int u) { return inner[nb - u]; };
  auto side_right = [&](int v) { return inner[3 * n - v]; };
  auto side_top = [&](int u) { return inner[u]; };
  const Point p00 = inner[nb], p10 = inner[3 * n], p01 = inner[0], p11 = inner[n];
  for (int v = 0; v <= 2 * n; ++v) {
    const double t = static_cast<double>(v) / (2 * n);
    const Point left{0.0, p00.z + t * (p01.z - p00.z)};
    for (int u = 0; u <= n; ++u) {
      const double s = static_cast<double>(u) / n;
      const Point b = side_bottom(u), rt = side_right(v), tp = side_top(u);
      double r = (1 - s) * left.r + s * rt.r + (1 - t) * b.r + t * tp.r -
                 ((1 - s) * (1 - t) * p00.r + s * (1 - t) * p10.r + (1 - s) * t * p01.r + s * t * p11.r);
      double z = (1 - s) * left.z + s * rt.z + (1 - t) * b.z + t * tp.z -
                 ((1 - s) * (1 - t) * p00.z + s * (1 - t) * p10.z + (1 - s) * t * p01.z + s * t * p11.z);
      if (u == 0) r = 0.0;
      add_node(mesh, part, r, center_z + z);
    }
  }
  add_grid_quads(mesh, part, first, n, 2 * n);

  // Node of boundary index i on the block (the O-grid's layer 0 is the block's boundary).
  auto block_node = [&](int i) {
    if (i <= n) return first + i + 2 * n * (n + 1);  // top row, u = i
    if (i <= 3 * n) return first + n + (3 * n - i) * (n + 1);  // right column, v = 3n - i
    return first + (nb - i);  // bottom row, u = 4n - i
  };

  // O-grid: straight lines from the block's boundary to the arc, layer j at fraction layer[j].
  const int ring_first = mesh.num_nodes();  // node (i, j >= 1) = ring_first + i + (j - 1)(nb + 1)
  for (int j = 1; j <= m; ++j) {
    for (int i = 0; i <= nb; ++i) {
      const Point p = j == m ? outer[i] : lerp(inner[i], outer[i], layer[j]);
      add_node(mesh, part, (i == 0 || i == nb) ? 0.0 : p.r, center_z + p.z);
    }
  }
  auto ring_node = [&](int i, int j) { return j == 0 ? block_node(i) : ring_first + i + (j - 1) * (nb + 1); };
  // i runs clockwise and j outwards, so (i, j) -> (i+1, j) -> (i+1, j+1) -> (i, j+1) is counter-clockwise.
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < nb; ++i) {
      add_quad(mesh, part, ring_node(i, j), ring_node(i + 1, j), ring_node(i + 1, j + 1), ring_node(i, j + 1));
    }
  }
}

std::vector<double> plate_radial_nodes(double radius, double size, double fine_radius, double growth, double max_size) {
  require(radius > 0 && size > 0, "plate needs radius > 0 and size > 0");
  require(growth >= 1, "plate growth must be >= 1");
  const double fine_end = fine_radius > 0 ? std::min(fine_radius, radius) : radius;
  const double tol = 1e-9 * radius;

  // The whole plate is fine: uniform widths as close to size as fits.
  auto uniform = [&](int count) {
    std::vector<double> nodes(count + 1);
    for (int k = 0; k < count; ++k) nodes[k] = radius * k / count;
    nodes[count] = radius;
    return nodes;
  };
  const int fine_cells = static_cast<int>(std::lround(fine_end / size));
  if (fine_end >= radius - tol || fine_cells * size >= radius - tol) {
    return uniform(std::max(1, static_cast<int>(std::lround(radius / size))));
  }
  max_size = std::max(max_size, size);

  // Beyond the fine zone, count graded cells of widths size q^k (capped at max_size) with q <= growth,
  // the fewest that reach the remaining length L at q = growth, and solve for the q that ends exactly
  // at radius. That needs count * size <= L (q >= 1: no cell narrower than size, no shrinking
  // neighbour); where it fails (only for a few graded cells) the fine zone gives up one cell.
  for (int nf = std::max(1, fine_cells); nf >= 1; --nf) {
    const double remaining = radius - nf * size;
    int count = 0;
    while (graded_length(count, size, growth, max_size) < remaining - tol) ++count;
    if (count * size > remaining + tol) continue;
    double lo = 1.0, hi = growth;  // graded_length rises with q: bisect to round-off
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (graded_length(count, size, mid, max_size) < remaining ? lo : hi) = mid;
    }
    const double q = lo;
    std::vector<double> nodes;
    nodes.reserve(nf + count + 1);
    for (int k = 0; k <= nf; ++k) nodes.push_back(k * size);
    double w = size;
    for (int k = 0; k < count; ++k) {
      w *= q;
      nodes.push_back(nodes.back() + std::min(w, max_size));
    }
    nodes.back() = radius;  // the last cell absorbs the bisection's round-off
    return nodes;
  }
  return uniform(std::max(1, static_cast<int>(std::lround(radius / size))));
}

void add_plate(Mesh& mesh, int part, double thickness, double radius, double front_z, const MeshSpec& spec,
               double fine_radius) {
  require(thickness > 0, "plate needs thickness > 0");
  const std::vector<double> rn = plate_radial_nodes(radius, spec.size, fine_radius, spec.growth, spec.max_size);
  const int cols = static_cast<int>(rn.size()) - 1;
  const int rows = std::max(1, static_cast<int>(std::lround(thickness / spec.size)));
  reserve(mesh, (cols + 1) * (rows + 1), cols * rows);
  const int first = mesh.num_nodes();
  const double back_z = front_z - thickness;
  for (int j = 0; j <= rows; ++j) {
    const double z = j == rows ? front_z : back_z + thickness * j / rows;
    for (int i = 0; i <= cols; ++i) add_node(mesh, part, rn[i], z);
  }
  add_grid_quads(mesh, part, first, cols, rows);
}

void add_block(Mesh& mesh, int part, double r_min, double r_max, double z_min, double z_max, int cells_r, int cells_z) {
  require(cells_r >= 1 && cells_z >= 1, "block needs cells_r >= 1 and cells_z >= 1");
  require(r_min >= 0 && r_max > r_min && z_max > z_min, "block needs 0 <= r_min < r_max and z_min < z_max");
  reserve(mesh, (cells_r + 1) * (cells_z + 1), cells_r * cells_z);
  const int first = mesh.num_nodes();
  for (int j = 0; j <= cells_z; ++j) {
    const double z = j == cells_z ? z_max : z_min + (z_max - z_min) * j / cells_z;
    for (int i = 0; i <= cells_r; ++i) {
      const double r = i == cells_r ? r_max : r_min + (r_max - r_min) * i / cells_r;
      add_node(mesh, part, r, z);
    }
  }
  add_grid_quads(mesh, part, first, cells_r, cells_z);
}

Mesh build_mesh(const Scene& scene) {
  const double sphere_size = sphere_mesh_size(scene.mesh);
  Mesh mesh;
  for (int k = 0; k < static_cast<int>(scene.parts.size()); ++k) {
    const PartSpec& p = scene.parts[k];
    switch (p.shape) {
      case Shape::sphere: add_sphere(mesh, k, p.diameter, p.center_z, sphere_size); break;
      case Shape::plate:
        add_plate(mesh, k, p.thickness, p.radius, p.front_z, plate_mesh_spec(scene.mesh, p),
                  plate_fine_radius(scene, p));
        break;
      case Shape::block: add_block(mesh, k, p.r_min, p.r_max, p.z_min, p.z_max, p.cells_r, p.cells_z); break;
    }
  }
  return mesh;
}

}  // namespace hvi
