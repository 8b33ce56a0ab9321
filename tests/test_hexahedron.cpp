// The 3D element and its pointwise physics (issue 15): the hexahedron's volume, mean gradient,
// patch test and hourglass vectors against exact figures, and the 3D stress update against the
// axisymmetric one it shares its physics with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "hex_mesher.hpp"
#include "hexahedron.hpp"
#include "material_io.hpp"
#include "material_point.hpp"
#include "mesher.hpp"
#include "part_model.hpp"
#include "strength_3d.hpp"

using namespace hvi;

namespace {

// A unit cube with every node moved by up to 0.15 of its size: no face planar, still valid.
struct Hex {
  double x[8], y[8], z[8];
};
Hex distorted_hex(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  Hex h;
  for (int i = 0; i < 8; ++i) {
    h.x[i] = 0.5 * (1 + kHexXi[i]) + jitter(rng);
    h.y[i] = 0.5 * (1 + kHexEta[i]) + jitter(rng);
    h.z[i] = 0.5 * (1 + kHexZeta[i]) + jitter(rng);
  }
  return h;
}

// Int det J over the reference cube by 3 x 3 x 3 Gauss points (exact: det J of a trilinear map
// has degree <= 2 in each natural coordinate). Independent of hexahedron.hpp's closed form.
double gauss_volume(const Hex& h) {
  const double pts[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, wts[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double v = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        double J[3][3] = {};
        for (int i = 0; i < 8; ++i) {
          const double xi = kHexXi[i], eta = kHexEta[i], zeta = kHexZeta[i];
          const double dn[3] = {xi * (1 + eta * pts[b]) * (1 + zeta * pts[c]) / 8,
                                eta * (1 + xi * pts[a]) * (1 + zeta * pts[c]) / 8,
                                zeta * (1 + xi * pts[a]) * (1 + eta * pts[b]) / 8};
          const double p[3] = {h.x[i], h.y[i], h.z[i]};
          for (int r = 0; r < 3; ++r)
            for (int s = 0; s < 3; ++s) J[r][s] += p[r] * dn[s];
        }
        const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                           J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
        v += wts[a] * wts[b] * wts[c] * det;
      }
  return v;
}

}  // namespace

TEST(Hexahedron, VolumeIsExactForAnyTrilinearElement) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Hex h = distorted_hex(seed);
    const double v = hex_geometry(h.x, h.y, h.z).volume;
    EXPECT_NEAR(v, gauss_volume(h), 1e-14) << "seed " << seed;
    EXPECT_TRUE(hex_corners_positive(h.x, h.y, h.z));
  }
  // and the unit cube, exactly
  const Hex cube = distorted_hex(0);
  Hex unit = cube;
  for (int i = 0; i < 8; ++i) {
    unit.x[i] = 0.5 * (1 + kHexXi[i]);
    unit.y[i] = 0.5 * (1 + kHexEta[i]);
    unit.z[i] = 0.5 * (1 + kHexZeta[i]);
  }
  EXPECT_DOUBLE_EQ(hex_geometry(unit.x, unit.y, unit.z).volume, 1.0);
}

// b_iI is dV/dx_iI: central differences of the volume agree to the differencing's round-off.
TEST(Hexahedron, MeanGradientIsTheVolumeDerivative) {
  Hex h = distorted_hex(7);
  const HexGeometry g = hex_geometry(h.x, h.y, h.z);
  const double eps = 1e-6;
  for (int i = 0; i < 8; ++i) {
    double* coord[3] = {&h.x[i], &h.y[i], &h.z[i]};
    const double* b[3] = {g.bx, g.by, g.bz};
    for (int k = 0; k < 3; ++k) {
      const double keep = *coord[k];
      *coord[k] = keep + eps;
      const double vp = hex_geometry(h.x, h.y, h.z).volume;
      *coord[k] = keep - eps;
      const double vm = hex_geometry(h.x, h.y, h.z).volume;
      *coord[k] = keep;
      EXPECT_NEAR(b[k][i], (vp - vm) / (2 * eps), 1e-9) << "node " << i << " axis " << k;
    }
  }
}

// Patch test: a linear velocity field v = v0 + G x gives D = sym(G) and w from skew(G) exactly on
// a distorted element, and the hourglass vectors are orthogonal to it (no hourglass force).
TEST(Hexahedron, LinearVelocityFieldIsReproducedExactly) {
  const Hex h = distorted_hex(3);
  const double G[3][3] = {{0.3, -1.2, 0.7}, {2.1, -0.4, 0.5}, {-0.9, 1.6, 0.2}}, v0[3] = {5, -3, 2};
  double vx[8], vy[8], vz[8];
  for (int i = 0; i < 8; ++i) {
    const double p[3] = {h.x[i], h.y[i], h.z[i]};
    double* v[3] = {&vx[i], &vy[i], &vz[i]};
    for (int r = 0; r < 3; ++r) *v[r] = v0[r] + G[r][0] * p[0] + G[r][1] * p[1] + G[r][2] * p[2];
  }
  const HexGeometry g = hex_geometry(h.x, h.y, h.z);
  const RateOfDeformation3 d = hex_rate_of_deformation(g, vx, vy, vz);
  EXPECT_NEAR(d.d_xx, G[0][0], 1e-13);
  EXPECT_NEAR(d.d_yy, G[1][1], 1e-13);
  EXPECT_NEAR(d.d_zz, G[2][2], 1e-13);
  EXPECT_NEAR(d.d_xy, 0.5 * (G[0][1] + G[1][0]), 1e-13);
  EXPECT_NEAR(d.d_yz, 0.5 * (G[1][2] + G[2][1]), 1e-13);
  EXPECT_NEAR(d.d_zx, 0.5 * (G[2][0] + G[0][2]), 1e-13);
  EXPECT_NEAR(d.w_x, 0.5 * (G[2][1] - G[1][2]), 1e-13);
  EXPECT_NEAR(d.w_y, 0.5 * (G[0][2] - G[2][0]), 1e-13);
  EXPECT_NEAR(d.w_z, 0.5 * (G[1][0] - G[0][1]), 1e-13);
  double gamma[4][8];
  hex_hourglass_vectors(g, h.x, h.y, h.z, gamma);
  for (int a = 0; a < 4; ++a) {
    double qx = 0, qy = 0, qz = 0;
    for (int i = 0; i < 8; ++i) {
      qx += gamma[a][i] * vx[i];
      qy += gamma[a][i] * vy[i];
      qz += gamma[a][i] * vz[i];
    }
    EXPECT_NEAR(qx, 0, 1e-12) << "mode " << a;
    EXPECT_NEAR(qy, 0, 1e-12) << "mode " << a;
    EXPECT_NEAR(qz, 0, 1e-12) << "mode " << a;
  }
}

// The butterfly section covers the quarter disc: total volume pi R^2 L / 4 to the polygon's
// chord error (n = 8: 16 segments on the arc, 1 - sin(x)/x ~ 1.6e-3 low), every element positive,
// and the nodes of the symmetry planes exactly on them.
TEST(HexMesher, QuarterCylinderCoversTheQuarterDisc) {
  Mesh3 mesh;
  const double R = 3e-3, L = 10e-3;
  add_quarter_cylinder(mesh, {R, 0.0, L, 8, 5}, 0);
  double v = 0;
  int on_x0 = 0, on_y0 = 0;
  for (const auto& hex : mesh.hexes) {
    double x[8], y[8], z[8];
    for (int i = 0; i < 8; ++i) {
      x[i] = mesh.x[hex[i]];
      y[i] = mesh.y[hex[i]];
      z[i] = mesh.z[hex[i]];
    }
    ASSERT_TRUE(hex_corners_positive(x, y, z));
    v += hex_geometry(x, y, z).volume;
  }
  for (int n = 0; n < mesh.num_nodes(); ++n) {
    on_x0 += mesh.x[n] == 0.0;
    on_y0 += mesh.y[n] == 0.0;
  }
  const double exact = std::numbers::pi * R * R * L / 4,
               chord = 16 * std::sin(std::numbers::pi / 32) / (std::numbers::pi / 2);
  std::printf("quarter cylinder: %d hexes, volume %.6e (exact %.6e, polygon %.6e)\n", mesh.num_elems(), v, exact,
              exact * chord);
  EXPECT_NEAR(v, exact, 2e-3 * exact);
  EXPECT_EQ(mesh.num_elems(), (8 * 8 + 8 * 16) * 5);
  EXPECT_EQ(on_x0, 17 * 6);  // 8 + 1 on the square's edge, 8 in the ring, per layer
  EXPECT_EQ(on_y0, 17 * 6);
}

// The 3D rotation is the axisymmetric path's: a spin in the x-z plane turns the 3D deviator
// (s_xx, s_zz, s_yy = hoop, s_zx) exactly as the r-z update turns (s_rr, s_zz, s_tt, s_rz), and a
// plastic step of the same rates returns to the same stress (the shared radial return).
TEST(Strength3D, PlaneSpinAndPlasticityMatchTheAxisymmetricUpdate) {
  const Material mat = load_material("aa6061-t6");
  const StrengthModel model = StrengthModel::from(mat, StrengthKind::mjc);
  DeviatoricState s2{150e6, -100e6, -50e6, 80e6, 0.01, 400};
  DeviatoricState3 s3{150e6, -50e6, -100e6, 0, 0, 80e6, 0.01, 400};
  const double dt = 1e-7, spin = 2e5;  // 2e-2 rad per step
  for (int step = 0; step < 50; ++step) {
    // rates that yield: 1e4/s along r, a hoop and shear part
    const double d_rr = 1.0e4, d_zz = -0.6e4, d_tt = -0.2e4, d_rz = 0.3e4;
    update_deviatoric_stress(model, s2, d_rr, d_zz, d_tt, d_rz, spin, dt, mat.density);
    RateOfDeformation3 d{};
    d.d_xx = d_rr;
    d.d_yy = d_tt;
    d.d_zz = d_zz;
    d.d_zx = d_rz;
    d.w_y = -spin;  // w_y = (dv_x/dz - dv_z/dx)/2: the opposite of the r-z spin (dv_z/dr - dv_r/dz)/2
    d.trace = d_rr + d_zz + d_tt;
    update_deviatoric_stress(model, s3, d, dt, mat.density);
  }
  const double scale = von_mises(s2);
  EXPECT_NEAR(s3.s_xx, s2.s_rr, 1e-12 * scale);
  EXPECT_NEAR(s3.s_zz, s2.s_zz, 1e-12 * scale);
  EXPECT_NEAR(s3.s_yy, s2.s_tt, 1e-12 * scale);
  EXPECT_NEAR(s3.s_zx, s2.s_rz, 1e-12 * scale);
  EXPECT_NEAR(s3.s_xy, 0.0, 1e-12 * scale);
  EXPECT_NEAR(s3.s_yz, 0.0, 1e-12 * scale);
  EXPECT_NEAR(s3.plastic_strain, s2.plastic_strain, 1e-14);
  EXPECT_GT(s2.plastic_strain, 0.01 + 1e-3);  // it did yield
}

// A rotation about any axis keeps the deviator's invariants (an exactly orthogonal turn).
TEST(Strength3D, RotationKeepsTheDeviatorNorm) {
  DeviatoricState3 st{100e6, -30e6, -70e6, 40e6, -25e6, 60e6, 0, 293};
  const double before = von_mises(st), trace = st.s_xx + st.s_yy + st.s_zz;
  for (int i = 0; i < 1000; ++i) rotate_deviator(st, 3e5, -1e5, 2e5, 1e-6);
  EXPECT_NEAR(von_mises(st), before, 1e-12 * before);
  EXPECT_NEAR(st.s_xx + st.s_yy + st.s_zz, trace, 1e-6 * before);
}

namespace {
// Total volume of a mesh's hexes, with every element checked for positive corner Jacobians.
double mesh_volume(const Mesh3& mesh, int& inverted) {
  double v = 0;
  inverted = 0;
  for (const auto& hex : mesh.hexes) {
    double x[8], y[8], z[8];
    for (int i = 0; i < 8; ++i) {
      x[i] = mesh.x[hex[i]];
      y[i] = mesh.y[hex[i]];
      z[i] = mesh.z[hex[i]];
    }
    inverted += !hex_corners_positive(x, y, z);
    v += hex_geometry(x, y, z).volume;
  }
  return v;
}
}  // namespace

// The cube-sphere as a quarter and as a half: every element valid, the volume that of the sphere
// to its facets' chord error (bounded by the inscribed polyhedron: within 2% at 8 cells across the
// radius), the half twice the quarter, the nodes of x = 0 and y = 0 exactly on the planes, and no
// node left unused (the blocks' shared nodes merged).
TEST(HexMesher, CubeSphereQuarterAndHalf) {
  const double D = 6e-3, h = 0.4e-3;
  Mesh3 quarter, half;
  add_ball(quarter, 0, D, 1e-3, h, Symmetry3::quarter);
  add_ball(half, 0, D, 1e-3, h, Symmetry3::half);
  int bad_q, bad_h;
  const double vq = mesh_volume(quarter, bad_q), vh = mesh_volume(half, bad_h);
  const double exact = std::numbers::pi * D * D * D / 6;
  std::printf(
      "cube-sphere D = 6 mm, h = 0.4 mm: quarter %d hexes, %d nodes, volume %.4f of the sphere's quarter; "
      "half %d hexes\n",
      quarter.num_elems(), quarter.num_nodes(), vq / (exact / 4), half.num_elems());
  EXPECT_EQ(bad_q, 0);
  EXPECT_EQ(bad_h, 0);
  EXPECT_NEAR(vq, exact / 4, 0.02 * exact / 4);
  EXPECT_LE(vq, exact / 4);  // facets inside the sphere
  EXPECT_NEAR(vh, 2 * vq, 1e-12 * vh);
  EXPECT_EQ(half.num_elems(), 2 * quarter.num_elems());
  std::vector<int> used(quarter.num_nodes(), 0);
  for (const auto& hex : quarter.hexes)
    for (int n : hex) used[n] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  double x_min = 1, y_min = 1;
  for (int n = 0; n < quarter.num_nodes(); ++n) {
    x_min = std::min(x_min, quarter.x[n]);
    y_min = std::min(y_min, quarter.y[n]);
  }
  EXPECT_EQ(x_min, 0.0);
  EXPECT_EQ(y_min, 0.0);
}

// The graded plate: its volume is the disc's to the chord error, its nodes along the x axis are
// the axisymmetric plate's radial nodes, and the half is twice the quarter.
TEST(HexMesher, GradedPlateFollowsTheAxisymmetricNodes) {
  MeshSpec spec;
  spec.size = 0.25e-3;
  const double R = 20e-3, t = 1e-3, fine = 3e-3;
  Mesh3 quarter, half;
  add_plate_3d(quarter, 0, t, R, 0.0, spec, fine, Symmetry3::quarter);
  add_plate_3d(half, 0, t, R, 0.0, spec, fine, Symmetry3::half);
  int bad_q, bad_h;
  const double vq = mesh_volume(quarter, bad_q), vh = mesh_volume(half, bad_h);
  const double exact = std::numbers::pi * R * R * t / 4;
  std::printf("graded plate R = 20 mm, fine 3 mm, h = 0.25 mm: quarter %d hexes, volume %.5f of the disc's quarter\n",
              quarter.num_elems(), vq / exact);
  EXPECT_EQ(bad_q, 0);
  EXPECT_EQ(bad_h, 0);
  EXPECT_NEAR(vq, exact, 2e-3 * exact);
  EXPECT_NEAR(vh, 2 * vq, 1e-12 * vh);
  // a fine zone reaching near the rim (the square's corner would lie outside it) still meshes
  Mesh3 narrow;
  add_plate_3d(narrow, 0, t, 4e-3, 0.0, spec, 3.5e-3, Symmetry3::half);
  int bad_n;
  const double vn = mesh_volume(narrow, bad_n);
  EXPECT_EQ(bad_n, 0);
  EXPECT_NEAR(vn, std::numbers::pi * 16e-6 * t / 2, 2e-3 * vn);
  const std::vector<double> rn = plate_radial_nodes(R, spec.size, fine, spec.growth, spec.max_size);
  std::vector<double> on_axis;
  for (int n = 0; n < quarter.num_nodes(); ++n)
    if (quarter.y[n] == 0.0 && quarter.z[n] == 0.0) on_axis.push_back(quarter.x[n]);
  std::sort(on_axis.begin(), on_axis.end());
  ASSERT_EQ(on_axis.size(), rn.size());
  for (std::size_t i = 0; i < rn.size(); ++i) EXPECT_NEAR(on_axis[i], rn[i], 1e-12) << i;
}
