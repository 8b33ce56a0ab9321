#include "hex_mesher.hpp"

#include "mesher.hpp"

#include <algorithm>
#include <cmath>
#include <map>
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

// The butterfly quarter section: an inner square [0, a]^2 of n x n cells and an outer ring whose
// radial lines run from the square's edge to the arc of radius R, with nodes at the fractions
// `ring` (increasing, the last 1) of each line.
Section butterfly_quarter(double a, int n, double R, const std::vector<double>& ring) {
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
  const int m = 2 * n, layers = static_cast<int>(ring.size());
  std::vector<int> lines((m + 1) * (layers + 1));
  for (int s = 0; s <= m; ++s) {
    const int edge = s <= n ? inner[n + (n + 1) * s] : inner[(m - s) + (n + 1) * n];
    const double theta = 0.5 * std::numbers::pi * s / m;
    // the last line exactly on the plane x = 0, where the symmetry constraint looks for it
    const double xa = s == m ? 0.0 : R * std::cos(theta), ya = R * std::sin(theta);
    lines[s] = edge;
    for (int l = 1; l <= layers; ++l) {
      const double f = ring[l - 1];
      lines[s + (m + 1) * l] = add(sec.x[edge] + f * (xa - sec.x[edge]), sec.y[edge] + f * (ya - sec.y[edge]));
    }
  }
  // Counter-clockwise: outward (l) then along the edge (s) turns anticlockwise about the axis.
  for (int l = 0; l < layers; ++l)
    for (int s = 0; s < m; ++s)
      sec.quads.push_back({lines[s + (m + 1) * l], lines[s + (m + 1) * (l + 1)], lines[s + 1 + (m + 1) * (l + 1)],
                           lines[s + 1 + (m + 1) * l]});
  return sec;
}

// The half section y >= 0 from the quarter: its mirror image in x = 0 added (quads reversed to
// stay counter-clockwise), the nodes on x = 0 shared.
void mirror_to_half(Section& sec) {
  const int n = static_cast<int>(sec.x.size());
  std::vector<int> image(n);
  for (int i = 0; i < n; ++i) {
    if (sec.x[i] == 0.0) {
      image[i] = i;
      continue;
    }
    image[i] = static_cast<int>(sec.x.size());
    sec.x.push_back(-sec.x[i]);
    sec.y.push_back(sec.y[i]);
  }
  const std::size_t quads = sec.quads.size();
  for (std::size_t q = 0; q < quads; ++q) {
    const auto c = sec.quads[q];
    sec.quads.push_back({image[c[0]], image[c[3]], image[c[2]], image[c[1]]});
  }
}

std::vector<double> uniform_fractions(int layers) {
  std::vector<double> f;
  for (int l = 1; l <= layers; ++l) f.push_back(l == layers ? 1.0 : double(l) / layers);
  return f;
}
}  // namespace

void add_quarter_cylinder(Mesh3& mesh, const QuarterCylinderSpec& spec, int part) {
  const int n = spec.cells;
  if (n < 1 || spec.cells_z < 1) throw std::invalid_argument("quarter cylinder: at least one cell each way");
  if (!(spec.radius > 0.0) || !(spec.z1 > spec.z0)) throw std::invalid_argument("quarter cylinder: empty");
  // The inner square reaches half the radius: its corner sits at 0.5 R sqrt(2) = 0.71 R, so the
  // outer cells stay close to square.
  extrude(mesh, butterfly_quarter(0.5 * spec.radius, n, spec.radius, uniform_fractions(n)), spec.z0, spec.z1,
          spec.cells_z, part);
}

void add_plate_3d(Mesh3& mesh, int part, double thickness, double radius, double front_z, const MeshSpec& spec,
                  double fine_radius, Symmetry3 symmetry) {
  if (!(thickness > 0.0)) throw std::invalid_argument("plate needs thickness > 0");
  // The radial nodes of the axisymmetric plate (mesher.hpp): uniform to the fine radius, graded
  // beyond it. The inner square spans the uniform part; the ring's lines take the graded nodes'
  // fractions, so along the x axis the nodes are the 2D plate's.
  const std::vector<double> rn = plate_radial_nodes(radius, spec.size, fine_radius, spec.growth, spec.max_size);
  int n = 1;
  while (n + 1 < static_cast<int>(rn.size()) - 1 &&
         std::abs((rn[n + 1] - rn[n]) - (rn[1] - rn[0])) <= 1e-9 * (rn[1] - rn[0]) && rn[n + 1] <= fine_radius)
    ++n;
  // The square's corner, at sqrt(2) times its side, must stay well inside the rim (at most
  // 0.85 R): a fine zone reaching near the rim leaves its outer cells to the ring. And at least one
  // ring layer.
  while (n > 1 && rn[n] > 0.6 * radius) --n;
  if (n >= static_cast<int>(rn.size()) - 1) n = static_cast<int>(rn.size()) - 2;
  if (n < 1) throw std::invalid_argument("plate: too few cells across its radius for the 3D mesh");
  const double a = rn[n];
  std::vector<double> ring;
  for (std::size_t k = n + 1; k < rn.size(); ++k) ring.push_back(k + 1 == rn.size() ? 1.0 : (rn[k] - a) / (radius - a));
  Section sec = butterfly_quarter(a, n, radius, ring);
  if (symmetry == Symmetry3::half) mirror_to_half(sec);
  const int rows = std::max(1, static_cast<int>(std::lround(thickness / spec.size)));
  extrude(mesh, sec, front_z - thickness, front_z, rows, part);
}

namespace {
// The cube-sphere of radius R about (0, 0, cz): an inner block of n^3 cells (n even) whose cube of
// half-side c = 0.4 R is pulled a quarter of the way towards the sphere of radius c sqrt 2 (convex
// sides, like the 2D butterfly's central block), and six shells of m layers from its faces to the
// sphere. Node positions come from integer indices through one function, so the blocks' shared
// nodes are bitwise equal and are merged by value.
struct CubeSphere {
  double R, cz, c;
  int n, m;
  static constexpr double kPull = 0.25;
  std::array<double, 3> inner(int i, int j, int k) const {
    const double p[3] = {c * (2.0 * i / n - 1.0), c * (2.0 * j / n - 1.0), c * (2.0 * k / n - 1.0)};
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (len == 0.0) return {0.0, 0.0, cz};
    const double t = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) / c;  // 1 on the cube's faces
    const double f = (1.0 - kPull) + kPull * t * c * std::sqrt(2.0) / len;
    return {f * p[0], f * p[1], cz + f * p[2]};
  }
  // layer l of the shell above the cube's surface node (i, j, k)
  std::array<double, 3> shell(int i, int j, int k, int l) const {
    if (l == 0) return inner(i, j, k);
    const auto q = inner(i, j, k);
    const double p[3] = {c * (2.0 * i / n - 1.0), c * (2.0 * j / n - 1.0), c * (2.0 * k / n - 1.0)};
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double f = l == m ? 1.0 : double(l) / m;
    const double s[3] = {R * p[0] / len, R * p[1] / len, cz + R * p[2] / len};
    return {q[0] + f * (s[0] - q[0]), q[1] + f * (s[1] - q[1]), q[2] + f * (s[2] - q[2])};
  }
};
}  // namespace

void add_ball(Mesh3& mesh, int part, double diameter, double center_z, double size, Symmetry3 symmetry) {
  if (!(diameter > 0.0) || !(size > 0.0)) throw std::invalid_argument("sphere needs diameter > 0 and size > 0");
  const double R = 0.5 * diameter;
  CubeSphere cs{R, center_z, 0.4 * R, 0, 0};
  cs.n = std::max(2, 2 * static_cast<int>(std::lround(0.6 * R / size)));  // even: x = 0, y = 0 are mesh planes
  cs.m = std::max(1, static_cast<int>(std::lround(0.45 * R / size)));
  const int n = cs.n, m = cs.m;
  // Collect the hexes of the whole sphere as coordinates, keep those on the model's side of the
  // symmetry planes (by centroid), then number the nodes by value.
  std::map<std::array<double, 3>, int> index;
  auto node = [&](const std::array<double, 3>& p) {
    auto [it, inserted] = index.try_emplace(p, mesh.num_nodes());
    if (inserted) {
      mesh.x.push_back(p[0]);
      mesh.y.push_back(p[1]);
      mesh.z.push_back(p[2]);
      mesh.node_part.push_back(part);
    }
    return it->second;
  };
  auto keep = [&](const std::array<std::array<double, 3>, 8>& h) {
    double x = 0, y = 0;
    for (const auto& p : h) {
      x += p[0];
      y += p[1];
    }
    return y > 0.0 && (symmetry == Symmetry3::half || x > 0.0);
  };
  auto emit = [&](const std::array<std::array<double, 3>, 8>& h) {
    if (!keep(h)) return;
    std::array<int, 8> ids;
    for (int i = 0; i < 8; ++i) ids[i] = node(h[i]);
    mesh.hexes.push_back(ids);
    mesh.elem_part.push_back(part);
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        emit({cs.inner(i, j, k), cs.inner(i + 1, j, k), cs.inner(i + 1, j + 1, k), cs.inner(i, j + 1, k),
              cs.inner(i, j, k + 1), cs.inner(i + 1, j, k + 1), cs.inner(i + 1, j + 1, k + 1),
              cs.inner(i, j + 1, k + 1)});
  // The six shells, each in a right-handed frame (u, v, outward w): e_u x e_v = e_w.
  struct Face {
    int u, v, w;  // axes
    bool plus;  // the face at index n (else 0) along w
  };
  const Face faces[6] = {{1, 2, 0, true},  {2, 1, 0, false}, {2, 0, 1, true},
                         {0, 2, 1, false}, {0, 1, 2, true},  {1, 0, 2, false}};
  for (const Face& f : faces) {
    auto at = [&](int a, int b, int l) {
      int idx[3];
      idx[f.u] = a;
      idx[f.v] = b;
      idx[f.w] = f.plus ? n : 0;
      return cs.shell(idx[0], idx[1], idx[2], l);
    };
    for (int l = 0; l < m; ++l)
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a)
          emit({at(a, b, l), at(a + 1, b, l), at(a + 1, b + 1, l), at(a, b + 1, l), at(a, b, l + 1),
                at(a + 1, b, l + 1), at(a + 1, b + 1, l + 1), at(a, b + 1, l + 1)});
  }
}

}  // namespace hvi
