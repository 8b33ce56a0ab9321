#pragma once
// The SPH smoothing kernel: the M4 cubic B-spline (Monaghan & Lattanzio 1985; Monaghan, Rep. Prog.
// Phys. 68, 1703, 2005, eq. 2.6), support 2h. The shape f(q), q = |x|/h, is shared by every
// dimension; only the normalisation differs, so a later 3D formulation reuses the pointwise code
// with kDimension = 3. The axisymmetric (area) form integrates over the r–z plane, so its kernel
// is the 2D one, normalised to Int W dA = 1 (Brookshaw 1985; García-Senz et al., MNRAS 392, 346,
// 2009, section 2): the ring's mass enters through the area density rho r (sph_axisymmetric.hpp).
#include <cmath>
#include <numbers>

namespace hvi {

inline constexpr double kSphSupport = 2.0;  // in units of h: W = 0 for |x| >= 2h

// f(q) = 1 - 3/2 q^2 + 3/4 q^3 (q < 1), 1/4 (2 - q)^3 (1 <= q < 2), 0 beyond.
inline double cubic_spline_shape(double q) {
  if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
  if (q < 2.0) {
    const double t = 2.0 - q;
    return 0.25 * t * t * t;
  }
  return 0.0;
}

// df/dq: -3 q + 9/4 q^2 (q < 1), -3/4 (2 - q)^2 (1 <= q < 2), 0 beyond (continuous at q = 1, 2).
inline double cubic_spline_shape_slope(double q) {
  if (q < 1.0) return -3.0 * q + 2.25 * q * q;
  if (q < 2.0) {
    const double t = 2.0 - q;
    return -0.75 * t * t;
  }
  return 0.0;
}

// sigma_d with Int W d^d x = 1: 2/3 (1D), 10/(7 pi) (2D), 1/pi (3D).
template <int kDimension>
inline constexpr double cubic_spline_normalisation() {
  if constexpr (kDimension == 1) return 2.0 / 3.0;
  else if constexpr (kDimension == 2) return 10.0 / (7.0 * std::numbers::pi);
  else return 1.0 / std::numbers::pi;
}

// h^k for a small whole k, by multiplication (std::pow costs a library call in the pair loops).
template <int kPower>
inline constexpr double whole_power(double h) {
  double p = 1.0;
  for (int i = 0; i < kPower; ++i) p *= h;
  return p;
}

// W(|x|, h) = sigma_d / h^d f(|x|/h).
template <int kDimension>
inline double sph_kernel(double distance, double h) {
  return cubic_spline_normalisation<kDimension>() / whole_power<kDimension>(h) * cubic_spline_shape(distance / h);
}

// dW/d|x| = sigma_d / h^(d+1) f'(|x|/h); the gradient is this times x / |x|.
template <int kDimension>
inline double sph_kernel_slope(double distance, double h) {
  return cubic_spline_normalisation<kDimension>() / whole_power<kDimension + 1>(h) *
         cubic_spline_shape_slope(distance / h);
}

// The axisymmetric form's kernel in the r–z plane.
inline double sph_kernel_rz(double distance, double h) { return sph_kernel<2>(distance, h); }
inline double sph_kernel_slope_rz(double distance, double h) { return sph_kernel_slope<2>(distance, h); }

}  // namespace hvi
