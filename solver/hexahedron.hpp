#pragma once
// Geometry of an 8-node hexahedron with one-point integration (issue 15, the 3D formulation): the
// uniform-strain element of Flanagan & Belytschko (Int. J. Numer. Meth. Eng. 17, 679, 1981).
// Nodes in the order of the natural coordinates (xi, eta, zeta):
//   0 (-,-,-)  1 (+,-,-)  2 (+,+,-)  3 (-,+,-)  4 (-,-,+)  5 (+,-,+)  6 (+,+,+)  7 (-,+,+),
// so that a right-handed element has positive volume. The mean gradient b_iI = Int dN_I/dx_i dV
// = dV/dx_iI is exact for the trilinear map, so a uniform stress gives forces that sum to zero and
// a linear velocity field the exact rate of deformation (the patch test, tests/test_hexahedron.cpp).
#include <algorithm>
#include <cmath>

namespace hvi {

// Natural coordinates of the nodes (the order above).
inline constexpr int kHexXi[8] = {-1, 1, 1, -1, -1, 1, 1, -1};
inline constexpr int kHexEta[8] = {-1, -1, 1, 1, -1, -1, 1, 1};
inline constexpr int kHexZeta[8] = {-1, -1, -1, -1, 1, 1, 1, 1};

// The six faces, each counter-clockwise seen from outside (outward normal by the right-hand rule).
inline constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                        {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

struct HexGeometry {
  double bx[8], by[8], bz[8];  // b_I = dV/dx_I = V dN_I/dx (mean over the element)
  double volume;
};

namespace detail {
// dV/dx_0 of the trilinear hexahedron, from the exact volume Int det J over the reference cube
// (derived symbolically; it is Flanagan & Belytschko's eq. 79 in this node order). The other nodes
// follow by the cube's rotations that carry node I to node 0 (kHexRotation), the y and z
// components by the cyclic exchange of the axes: b_y(z, x), b_z(x, y).
inline double hex_dvdx0(const double y[8], const double z[8], const int (&p)[8]) {
  return (y[p[1]] * (z[p[4]] + z[p[5]] - z[p[2]] - z[p[3]]) + y[p[2]] * (z[p[1]] - z[p[3]]) +
          y[p[3]] * (z[p[1]] + z[p[2]] - z[p[4]] - z[p[7]]) + y[p[4]] * (z[p[3]] + z[p[7]] - z[p[1]] - z[p[5]]) +
          y[p[5]] * (z[p[4]] - z[p[1]]) + y[p[7]] * (z[p[3]] - z[p[4]])) /
         12.0;
}
// kHexRotation[I][j]: the node that plays node j's part when node I is taken as node 0.
inline constexpr int kHexRotation[8][8] = {{0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 4, 5, 2, 3, 7, 6}, {2, 3, 0, 1, 6, 7, 4, 5},
                                           {3, 2, 6, 7, 0, 1, 5, 4}, {4, 5, 1, 0, 7, 6, 2, 3}, {5, 4, 7, 6, 1, 0, 3, 2},
                                           {6, 7, 3, 2, 5, 4, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0}};
}  // namespace detail

inline HexGeometry hex_geometry(const double x[8], const double y[8], const double z[8]) {
  HexGeometry g;
  double v = 0;
  for (int i = 0; i < 8; ++i) {
    const int(&p)[8] = detail::kHexRotation[i];
    g.bx[i] = detail::hex_dvdx0(y, z, p);
    g.by[i] = detail::hex_dvdx0(z, x, p);
    g.bz[i] = detail::hex_dvdx0(x, y, p);
    v += x[i] * g.bx[i];  // V is linear in the x coordinates: V = sum x_I dV/dx_I
  }
  g.volume = v;
  return g;
}

// A hexahedron is usable by one-point integration while the Jacobian is positive at every corner
// (the triple product of the three edges leaving it, in the natural directions): a positive total
// volume alone lets a corner fold through.
inline bool hex_corners_positive(const double x[8], const double y[8], const double z[8]) {
  // each node's neighbours along xi, eta and zeta
  static constexpr int kNeighbours[8][3] = {{1, 3, 4}, {0, 2, 5}, {3, 1, 6}, {2, 0, 7},
                                            {5, 7, 0}, {4, 6, 1}, {7, 5, 2}, {6, 4, 3}};
  for (int i = 0; i < 8; ++i) {
    const int* nb = kNeighbours[i];
    double e[3][3];
    for (int k = 0; k < 3; ++k) {
      e[k][0] = x[nb[k]] - x[i];
      e[k][1] = y[nb[k]] - y[i];
      e[k][2] = z[nb[k]] - z[i];
    }
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    // An edge towards the neighbour runs against the natural direction when the corner's own
    // coordinate is +1: the Jacobian's sign is det times the product of the three signs.
    if (!(-kHexXi[i] * kHexEta[i] * kHexZeta[i] * det > 0.0)) return false;
  }
  return true;
}

// Characteristic length for the CFL limit: the volume over the largest face area (LS-DYNA's rule
// for solids, Hallquist, LS-DYNA Theory Manual §19), each face's area that of its bilinear patch
// from the two diagonals.
inline double hex_length(const double x[8], const double y[8], const double z[8], double volume) {
  double a_max = 0;
  for (const auto& f : kHexFaces) {
    const double d1[3] = {x[f[2]] - x[f[0]], y[f[2]] - y[f[0]], z[f[2]] - z[f[0]]};
    const double d2[3] = {x[f[3]] - x[f[1]], y[f[3]] - y[f[1]], z[f[3]] - z[f[1]]};
    const double c[3] = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]};
    a_max = std::max(a_max, 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  }
  return volume / a_max;
}

// Rate of deformation and spin at the centroid from the mean gradient: L_ij = sum_I v_iI b_jI / V,
// D = (L + L^T)/2, the spin vector w (W v = w x v for W = (L - L^T)/2).
struct RateOfDeformation3 {
  double d_xx, d_yy, d_zz, d_xy, d_yz, d_zx;
  double w_x, w_y, w_z;
  double trace;
};

inline RateOfDeformation3 hex_rate_of_deformation(const HexGeometry& g, const double vx[8], const double vy[8],
                                                  const double vz[8]) {
  double L[3][3] = {};
  for (int i = 0; i < 8; ++i) {
    const double b[3] = {g.bx[i], g.by[i], g.bz[i]};
    for (int j = 0; j < 3; ++j) {
      L[0][j] += vx[i] * b[j];
      L[1][j] += vy[i] * b[j];
      L[2][j] += vz[i] * b[j];
    }
  }
  const double inv_v = 1.0 / g.volume;
  for (auto& row : L)
    for (double& l : row) l *= inv_v;
  RateOfDeformation3 d;
  d.d_xx = L[0][0];
  d.d_yy = L[1][1];
  d.d_zz = L[2][2];
  d.d_xy = 0.5 * (L[0][1] + L[1][0]);
  d.d_yz = 0.5 * (L[1][2] + L[2][1]);
  d.d_zx = 0.5 * (L[2][0] + L[0][2]);
  d.w_x = 0.5 * (L[2][1] - L[1][2]);
  d.w_y = 0.5 * (L[0][2] - L[2][0]);
  d.w_z = 0.5 * (L[1][0] - L[0][1]);
  d.trace = d.d_xx + d.d_yy + d.d_zz;
  return d;
}

// Flanagan–Belytschko hourglass shape vectors gamma_a = h_a - (h_a . x_j) b_j / V for the four
// modes h = (eta zeta, zeta xi, xi eta, xi eta zeta) at the nodes: orthogonal to every linear
// field, so the hourglass force does no work on a uniform deformation or a rigid motion.
inline void hex_hourglass_vectors(const HexGeometry& g, const double x[8], const double y[8], const double z[8],
                                  double gamma[4][8]) {
  double h[4][8];
  for (int i = 0; i < 8; ++i) {
    h[0][i] = kHexEta[i] * kHexZeta[i];
    h[1][i] = kHexZeta[i] * kHexXi[i];
    h[2][i] = kHexXi[i] * kHexEta[i];
    h[3][i] = kHexXi[i] * kHexEta[i] * kHexZeta[i];
  }
  const double inv_v = 1.0 / g.volume;
  for (int a = 0; a < 4; ++a) {
    double hx = 0, hy = 0, hz = 0;
    for (int i = 0; i < 8; ++i) {
      hx += h[a][i] * x[i];
      hy += h[a][i] * y[i];
      hz += h[a][i] * z[i];
    }
    for (int i = 0; i < 8; ++i) gamma[a][i] = h[a][i] - (hx * g.bx[i] + hy * g.by[i] + hz * g.bz[i]) * inv_v;
  }
}

}  // namespace hvi
