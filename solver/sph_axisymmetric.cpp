#include "sph_axisymmetric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "material_point.hpp"
#include "sound_speed.hpp"
#include "sph_kernel.hpp"

namespace hvi {

namespace {

// h = smoothing_factor sqrt(A), A = m / (rho r) the ring's section, counted at no larger a radius
// than its section radius (SphParticleStore::section_radius).
double smoothing_length(const SphParams& params, const SphParticleStore& P, int i, double density, double r) {
  return params.smoothing_factor * std::sqrt(P.mass[i] / (density * std::min(r, P.section_radius[i])));
}

// The mirror points: the particles first (sign +1), then a ghost at -r (sign -1) of every particle
// closer to the axis than the largest support, so every pair with the axis' far side is found.
void build_points(const SphParticleStore& P, SphWorkspace& w, const double* r, const double* z) {
  const int n = P.size();
  double h_max = 0;
  for (int i = 0; i < n; ++i) h_max = std::max(h_max, P.h[i]);
  w.particle.resize(n);
  w.r.resize(n);
  w.z.resize(n);
  w.h.resize(n);
  for (int i = 0; i < n; ++i) {
    w.particle[i] = i;
    w.r[i] = r[i];
    w.z[i] = z[i];
    w.h[i] = P.h[i];
  }
  for (int i = 0; i < n; ++i) {
    if (r[i] >= kSphSupport * h_max) continue;
    w.particle.push_back(i);
    w.r.push_back(-r[i]);
    w.z.push_back(z[i]);
    w.h.push_back(P.h[i]);
  }
}

// Velocities of the points (a ghost's v_r reversed).
void point_velocities(SphWorkspace& w, int n, const double* vr, const double* vz) {
  const int np = static_cast<int>(w.particle.size());
  w.vr.resize(np);
  w.vz.resize(np);
  for (int p = 0; p < np; ++p) {
    const int i = w.particle[p];
    w.vr[p] = p < n ? vr[i] : -vr[i];
    w.vz[p] = vz[i];
  }
}

// Artificial stress of one particle (Gray, Monaghan & Swift 2001, eqs. 4.8–4.11 in 2D): the
// in-plane stress is rotated to its principal axes, each tensile principal stress s' gives
// R' = -epsilon s' / rho^2 (compressive ones none), and R is rotated back.
void artificial_stress(double eps, double s_rr, double s_zz, double s_rz, double rho, double& R_rr, double& R_zz,
                       double& R_rz) {
  const double theta = 0.5 * std::atan2(2.0 * s_rz, s_rr - s_zz);
  const double c = std::cos(theta), s = std::sin(theta);
  const double p1 = c * c * s_rr + 2.0 * c * s * s_rz + s * s * s_zz;
  const double p2 = s * s * s_rr - 2.0 * c * s * s_rz + c * c * s_zz;
  const double r1 = p1 > 0.0 ? -eps * p1 / (rho * rho) : 0.0, r2 = p2 > 0.0 ? -eps * p2 / (rho * rho) : 0.0;
  R_rr = c * c * r1 + s * s * r2;
  R_zz = s * s * r1 + c * c * r2;
  R_rz = c * s * (r1 - r2);
}

// Smallest det B at which an intact particle's gradient is corrected (SphParams::gradient_correction):
// a particle at a straight free surface has det B about 1/2, at a corner about 1/4; below a tenth
// it has too few neighbours for B to be trusted.
constexpr double kSphMinCorrectionDeterminant = 0.1;

// Symmetrised kernel gradient, grad_a W_ab = (1/2)(W'(d, h_a) + W'(d, h_b)) x_ab / d.
double symmetric_slope_over_distance(double d, double ha, double hb) {
  return 0.5 * (sph_kernel_slope_rz(d, ha) + sph_kernel_slope_rz(d, hb)) / d;
}

// The gradient correction of intact particles (SphParams::gradient_correction; Randles & Libersky,
// CMAME 139, 375, 1996; Bonet & Lok, CMAME 180, 97, 1999). With the neighbours' own volumes
// m_b / eta_b as weights, the sum for the velocity gradient gives L B with
//   B_a = -sum_b (m_b / eta_b) (x_a - x_b) (x) grad_a W_ab,
// the identity inside a body but short of it within a kernel's reach of a free surface. Corrected,
// an intact particle's rates are L B^-1 (exact for a linear field), and its stress acts in the
// pair force as sigma_a / (rho_a eta_b) B_a^-T grad W, conjugate to those rates (the forces' work
// is the stress power; the pair forces still cancel); its Courant step shrinks by the square root
// of B^-1's norm. Fractured particles keep B^-1 = I. Skipped where det B falls below a tenth.
void correction_matrices(const SphParticleStore& P, SphWorkspace& w, int n) {
  for (auto* v : {&w.binv_rr, &w.binv_rz, &w.binv_zr, &w.binv_zz}) v->assign(n, 0.0);
  const int npairs = w.pairs.size();
  for (int k = 0; k < npairs; ++k) {
    const int a = w.pairs.i[k], b = w.pairs.j[k];
    if (a >= n) continue;
    const int i = w.particle[a], j = w.particle[b];
    const double dr = w.r[a] - w.r[b], dz = w.z[a] - w.z[b];
    const double g = symmetric_slope_over_distance(std::sqrt(dr * dr + dz * dz), P.h[i], P.h[j]);
    const double gr = g * dr, gz = g * dz;
    if (!P.fractured[i]) {
      const double ca = -P.mass[j] / (P.density[j] * std::abs(w.r[b]));
      w.binv_rr[i] += ca * dr * gr;
      w.binv_rz[i] += ca * dr * gz;
      w.binv_zr[i] += ca * dz * gr;
      w.binv_zz[i] += ca * dz * gz;
    }
    if (b < n && !P.fractured[j]) {  // for b both signs reversed, as in L
      const double cb = -P.mass[i] / (P.density[i] * std::abs(w.r[a]));
      w.binv_rr[j] += cb * dr * gr;
      w.binv_rz[j] += cb * dr * gz;
      w.binv_zr[j] += cb * dz * gr;
      w.binv_zz[j] += cb * dz * gz;
    }
  }
  for (int i = 0; i < n; ++i) {  // B -> B^-1 (the identity where not corrected)
    const double brr = w.binv_rr[i], brz = w.binv_rz[i], bzr = w.binv_zr[i], bzz = w.binv_zz[i];
    const double det = brr * bzz - brz * bzr;
    if (P.fractured[i] || !(det > kSphMinCorrectionDeterminant)) {
      w.binv_rr[i] = w.binv_zz[i] = 1.0;
      w.binv_rz[i] = w.binv_zr[i] = 0.0;
      continue;
    }
    w.binv_rr[i] = bzz / det;
    w.binv_rz[i] = -brz / det;
    w.binv_zr[i] = -bzr / det;
    w.binv_zz[i] = brr / det;
  }
}

}  // namespace

double initialise_sph(SphParticleStore& P, const SphMaterials& materials, const SphParams& params, SphWorkspace& work,
                      int first) {
  const int n = P.size();
  double dt = std::numeric_limits<double>::max();
  for (int i = first; i < n; ++i) {
    const PartModel& m = materials.of(P, i);
    if (!(P.section_radius[i] > 0.0)) P.section_radius[i] = std::numeric_limits<double>::infinity();  // intact
    P.h[i] = smoothing_length(params, P, i, P.density[i], P.r[i]);
    const double mu = P.density[i] / m.density0 - 1.0, v0 = P.mass[i] / m.density0;
    // The EOS pressure with the EOS's own cut-offs (update_pressure): none in tension for
    // fractured material, the spall strength for intact.
    P.pressure[i] = eos_pressure(m.eos, mu, P.energy[i] / v0);
    if (m.eos.tension_limit > 0.0 && P.pressure[i] < -m.eos.tension_limit) P.pressure[i] = -m.eos.tension_limit;
    if (m.eos.no_tension && P.pressure[i] < 0.0) P.pressure[i] = 0.0;
    const double k = eos_bulk_stiffness(m.eos, mu, P.energy[i] / v0, P.pressure[i]);
    P.sound_speed[i] = sound_speed(m, k, P.density[i]);
    dt = std::min(dt, params.courant * P.h[i] / (std::max(params.viscosity_linear, 1.0) * P.sound_speed[i]));
  }
  work.max_mu.assign(n, 0.0);
  return dt;
}

std::string calc_sph_accelerations(SphParticleStore& P, const SphParams& params, SphWorkspace& w) {
  const int n = P.size();
  for (int i = 0; i < n; ++i) P.h[i] = smoothing_length(params, P, i, P.density[i], P.r[i]);

  // --- Forces at x^n from sigma^n (pair loop), with the viscosity of v^{n-1/2}. -----------------
  build_points(P, w, P.r.data(), P.z.data());
  point_velocities(w, n, P.vr.data(), P.vz.data());
  const int np = static_cast<int>(w.particle.size());
  find_sph_pairs(np, w.r.data(), w.z.data(), w.h.data(), w.cells, w.pairs);
  const int npairs = w.pairs.size();

  // The gradient correction (SphParams::gradient_correction), where an intact particle needs it.
  const bool any_intact =
      params.gradient_correction && std::find(P.fractured.begin(), P.fractured.end(), 0) != P.fractured.end();
  if (any_intact) correction_matrices(P, w, n);
  else
    for (auto* v : {&w.binv_rr, &w.binv_rz, &w.binv_zr, &w.binv_zz}) v->clear();
  for (auto* v : {&w.stress_rr, &w.stress_zz, &w.stress_rz, &w.stress_zr, &w.art_rr, &w.art_zz, &w.art_rz})
    v->resize(np);
  for (int p = 0; p < np; ++p) {
    const int i = w.particle[p];
    const double sign = p < n ? 1.0 : -1.0;  // s_rz and R_rz are odd in r
    const double rho = P.density[i], r = P.r[i];
    const double s_rr = P.s_rr[i] - P.pressure[i], s_zz = P.s_zz[i] - P.pressure[i], s_rz = sign * P.s_rz[i];
    const double inv = 1.0 / (rho * rho * r);
    w.stress_rr[p] = s_rr * inv;
    w.stress_zz[p] = s_zz * inv;
    w.stress_rz[p] = w.stress_zr[p] = s_rz * inv;
    if (any_intact && !P.fractured[i]) {
      // sigma / (rho^2 r) B^-T (correction_matrices); a ghost's B^-1 is its particle's mirrored.
      const double irr = w.binv_rr[i], irz = sign * w.binv_rz[i], izr = sign * w.binv_zr[i], izz = w.binv_zz[i];
      const double mrr = s_rr * inv, mrz = s_rz * inv, mzz = s_zz * inv;
      w.stress_rr[p] = mrr * irr + mrz * irz;
      w.stress_rz[p] = mrr * izr + mrz * izz;
      w.stress_zr[p] = mrz * irr + mzz * irz;
      w.stress_zz[p] = mrz * izr + mzz * izz;
    }
    double R_rr = 0, R_zz = 0, R_rz = 0;
    if (params.artificial_stress > 0.0)
      artificial_stress(params.artificial_stress, s_rr, s_zz, s_rz, rho, R_rr, R_zz, R_rz);
    w.art_rr[p] = R_rr / r;
    w.art_zz[p] = R_zz / r;
    w.art_rz[p] = R_rz / r;
  }
  for (auto* v : {&w.ar, &w.az, &w.heating, &w.axis_acceleration, &w.max_mu}) v->assign(n, 0.0);
  w.pair_extra_r.assign(npairs, 0.0);
  w.pair_extra_z.assign(npairs, 0.0);
  const double alpha = params.viscosity_linear, beta = params.viscosity_quadratic;
  for (int k = 0; k < npairs; ++k) {
    const int a = w.pairs.i[k], b = w.pairs.j[k];  // a < b: if a is a ghost, so is b
    if (a >= n) continue;
    const int i = w.particle[a], j = w.particle[b];
    const bool b_real = b < n;
    const double dr = w.r[a] - w.r[b], dz = w.z[a] - w.z[b];
    const double d = std::sqrt(dr * dr + dz * dz);
    if (!(d > 0.0)) return "two SPH particles at the same place";
    const double ha = P.h[i], hb = P.h[j], h_mean = 0.5 * (ha + hb);
    const double g = symmetric_slope_over_distance(d, ha, hb);
    const double gr = g * dr, gz = g * dz;  // grad_a W_ab
    // Stress: [sigma_a/(rho_a^2 r_a) + sigma_b/(rho_b^2 r_b)] . grad W
    // With the gradient correction an intact particle's stress term carries its neighbour's area
    // density, sigma_a / (rho_a eta_b) B_a^-T, conjugate to its rates' volume weights m_b / eta_b
    // (correction_matrices); otherwise qa = qb = 1, which leaves the plain sum exact to the bit.
    double qa = 1.0, qb = 1.0;
    if (any_intact && (!P.fractured[i] || !P.fractured[j])) {
      const double eta_a = P.density[i] * std::abs(w.r[a]), eta_b = P.density[j] * std::abs(w.r[b]);
      if (!P.fractured[i]) qa = eta_a / eta_b;
      if (!P.fractured[j]) qb = eta_b / eta_a;
    }
    const double f_r =
        (qa * w.stress_rr[a] + qb * w.stress_rr[b]) * gr + (qa * w.stress_rz[a] + qb * w.stress_rz[b]) * gz;
    const double f_z =
        (qa * w.stress_zr[a] + qb * w.stress_zr[b]) * gr + (qa * w.stress_zz[a] + qb * w.stress_zz[b]) * gz;
    // Artificial stress, weighted by (W(d)/W(dp))^n with dp the mean spacing h / smoothing_factor.
    double x_r = 0, x_z = 0;
    if (params.artificial_stress > 0.0) {
      const double ratio = sph_kernel_rz(d, h_mean) / sph_kernel_rz(h_mean / params.smoothing_factor, h_mean);
      const double fn = params.artificial_stress_exponent == 4.0 ? (ratio * ratio) * (ratio * ratio)
                                                                 : std::pow(ratio, params.artificial_stress_exponent);
      x_r = fn * ((w.art_rr[a] + w.art_rr[b]) * gr + (w.art_rz[a] + w.art_rz[b]) * gz);
      x_z = fn * ((w.art_rz[a] + w.art_rz[b]) * gr + (w.art_zz[a] + w.art_zz[b]) * gz);
    }
    // Monaghan viscosity, approaching pairs only: mu = h v.x / (d^2 + 0.01 h^2),
    // Pi = (-alpha c mu + beta mu^2) / (rho_ab r_ab), the area density of the pair.
    const double v_dot_x = (w.vr[a] - w.vr[b]) * dr + (w.vz[a] - w.vz[b]) * dz;
    if (v_dot_x < 0.0) {
      const double mu = h_mean * v_dot_x / (d * d + 0.01 * h_mean * h_mean);
      const double c = 0.5 * (P.sound_speed[i] + P.sound_speed[j]), rho = 0.5 * (P.density[i] + P.density[j]);
      const double r_mean = 0.5 * (P.r[i] + P.r[j]);
      // Balsara's factor on the linear term (SphParams::shear_limiter); a ghost carries its particle's.
      const double shear = params.shear_limiter ? 0.5 * (P.viscosity_factor[i] + P.viscosity_factor[j]) : 1.0;
      const double Pi = (-shear * alpha * c * mu + beta * mu * mu) / (rho * r_mean);
      x_r -= Pi * gr;
      x_z -= Pi * gz;
      w.max_mu[i] = std::max(w.max_mu[i], -mu);
      if (b_real) w.max_mu[j] = std::max(w.max_mu[j], -mu);
    }
    w.pair_extra_r[k] = x_r;
    w.pair_extra_z[k] = x_z;
    w.ar[i] += P.mass[j] * (f_r + x_r);
    w.az[i] += P.mass[j] * (f_z + x_z);
    if (b_real) {
      w.ar[j] -= P.mass[i] * (f_r + x_r);
      w.az[j] -= P.mass[i] * (f_z + x_z);
    } else if (params.axis_correction) {
      // The axis correction (docs/solver.md): a ghost carries |r| sigma, even in r, where the
      // continuation of r sigma_rr across the axis is odd; for a uniform stress the pair sum then
      // estimates dr/dr short by the ghosts' share sum_g A_g 2 |r_g| dW/dr (A = m / (rho r) the
      // ring's section), and the hoop term no longer balances it (measured: the rings at the axis
      // of a squeezed cylinder pushed 0.7% off their path; tests/test_sph.cpp). Each ghost's share
      // is given back with its own particle's sigma_rr, which a uniform stress makes the same as
      // the particle's: weighted by the particle's own stress, a hot particle near the axis fed
      // its own pressure back (the correction's work heats it, sigma_rr grows with the heat) and
      // ran away at 14 km/s (docs/solver.md "SPH debris that runs").
      const double area = P.mass[j] / (P.density[j] * P.r[j]);
      w.axis_acceleration[i] += area * 2.0 * P.r[j] * gr * (P.s_rr[j] - P.pressure[j]);
    }
  }
  // Hoop term -sigma_tt / (rho r), and the axis correction -(sigma_rr deficit) / (rho r) that
  // gives the missing share back; its work heats the particle below, like the viscosity's, so the
  // energy stays balanced without touching the continuity equation.
  for (int i = 0; i < n; ++i) {
    const double rho_r = P.density[i] * P.r[i];
    const double s_tt = P.s_tt[i] - P.pressure[i];
    w.axis_acceleration[i] *= -1.0 / rho_r;
    w.ar[i] += -s_tt / rho_r + w.axis_acceleration[i];
  }
  w.vr_old.assign(P.vr.begin(), P.vr.end());
  w.vz_old.assign(P.vz.begin(), P.vz.end());
  return {};
}

SphStep update_sph_material(SphParticleStore& P, const SphMaterials& materials, const SphParams& params,
                            SphWorkspace& w, double dt) {
  const int n = P.size(), np = static_cast<int>(w.particle.size()), npairs = w.pairs.size();
  const double alpha = params.viscosity_linear, beta = params.viscosity_quadratic;
  SphStep out;
  // The viscous and artificial-stress pair forces heat the pair by minus their work on the mean
  // velocities, half to each (a ghost's half is its mirror pair's).
  for (int k = 0; k < npairs; ++k) {
    const int a = w.pairs.i[k], b = w.pairs.j[k];
    if (a >= n) continue;
    const int i = w.particle[a], j = w.particle[b];
    const double sign_b = b < n ? 1.0 : -1.0;
    const double du_r = 0.5 * (w.vr_old[i] + P.vr[i]) - sign_b * 0.5 * (w.vr_old[j] + P.vr[j]);
    const double du_z = 0.5 * (w.vz_old[i] + P.vz[i]) - 0.5 * (w.vz_old[j] + P.vz[j]);
    const double heat = -P.mass[i] * P.mass[j] * (w.pair_extra_r[k] * du_r + w.pair_extra_z[k] * du_z) * dt;
    w.heating[i] += 0.5 * heat;
    if (b < n) w.heating[j] += 0.5 * heat;
  }
  for (int i = 0; i < n; ++i) w.heating[i] -= P.mass[i] * w.axis_acceleration[i] * 0.5 * (w.vr_old[i] + P.vr[i]) * dt;

  // --- Rates on the half-step geometry x^{n+1/2} = x^n + dt/2 v^{n+1/2}. --------------------------
  for (int p = 0; p < np; ++p) {
    const int i = w.particle[p];
    const double r_half = P.r[i] + 0.5 * dt * P.vr[i];
    w.r[p] = p < n ? r_half : -r_half;
    w.z[p] = P.z[i] + 0.5 * dt * P.vz[i];
  }
  point_velocities(w, n, P.vr.data(), P.vz.data());
  for (auto* v : {&w.l_rr, &w.l_rz, &w.l_zr, &w.l_zz}) v->assign(n, 0.0);
  const bool corrected = !w.binv_rr.empty();  // intact particles' rates take volume weights m_b / eta_b
  for (int k = 0; k < npairs; ++k) {
    const int a = w.pairs.i[k], b = w.pairs.j[k];
    if (a >= n) continue;
    const int i = w.particle[a], j = w.particle[b];
    const double dr = w.r[a] - w.r[b], dz = w.z[a] - w.z[b];
    const double d = std::sqrt(dr * dr + dz * dz);
    const double g = symmetric_slope_over_distance(d, P.h[i], P.h[j]);
    const double gr = g * dr, gz = g * dz;
    const double ur = w.vr[a] - w.vr[b], uz = w.vz[a] - w.vz[b];
    // L_a = -(1/eta_a) sum m_b (v_a - v_b) (x) grad_a W; for b the same with both signs reversed.
    const double ca =
        -P.mass[j] / (corrected && !P.fractured[i] ? P.density[j] * std::abs(w.r[b]) : P.density[i] * std::abs(w.r[a]));
    w.l_rr[i] += ca * ur * gr;
    w.l_rz[i] += ca * ur * gz;
    w.l_zr[i] += ca * uz * gr;
    w.l_zz[i] += ca * uz * gz;
    if (b < n) {
      const double cb = -P.mass[i] / (corrected && !P.fractured[j] ? P.density[i] * std::abs(w.r[a])
                                                                   : P.density[j] * std::abs(w.r[b]));
      w.l_rr[j] += cb * ur * gr;
      w.l_rz[j] += cb * ur * gz;
      w.l_zr[j] += cb * uz * gr;
      w.l_zz[j] += cb * uz * gz;
    }
  }
  // With the gradient correction, an intact particle's in-plane rates are L B^-1
  // (correction_matrices). The hoop rate v_r / r is exact already.
  if (!w.binv_rr.empty())
    for (int i = 0; i < n; ++i) {
      if (P.fractured[i]) continue;
      const double irr = w.binv_rr[i], irz = w.binv_rz[i], izr = w.binv_zr[i], izz = w.binv_zz[i];
      const double lrr = w.l_rr[i], lrz = w.l_rz[i], lzr = w.l_zr[i], lzz = w.l_zz[i];
      w.l_rr[i] = lrr * irr + lrz * izr;
      w.l_rz[i] = lrr * irz + lrz * izz;
      w.l_zr[i] = lzr * irr + lzz * izr;
      w.l_zz[i] = lzr * irz + lzz * izz;
    }

  // --- The material update of every particle to n+1, and its stable step. ------------------------
  double dt_next = std::numeric_limits<double>::max();
  for (int i = 0; i < n; ++i) {
    const PartModel& model = materials.of(P, i);
    const double r_half = P.r[i] + 0.5 * dt * P.vr[i];
    RateOfDeformation d;
    d.d_tt = P.vr[i] / r_half;
    d.d_rr = w.l_rr[i];
    d.d_zz = w.l_zz[i];
    d.d_rz = 0.5 * (w.l_rz[i] + w.l_zr[i]);
    d.spin = 0.5 * (w.l_zr[i] - w.l_rz[i]);  // (dv_z/dr - dv_r/dz) / 2, as strength.hpp takes it
    d.trace = d.d_rr + d.d_zz + d.d_tt;
    // Continuity, time-centred: rho^{n+1} = rho^n (1 - tr D dt/2) / (1 + tr D dt/2).
    const double rho_old = P.density[i];
    double rho = rho_old * (1.0 - 0.5 * d.trace * dt) / (1.0 + 0.5 * d.trace * dt);
    bool vapour_held = false;  // at the smallest density (SphParams::min_density_fraction)
    if (model.eos.no_tension) {
      // Fractured material pulled apart opens voids between its fragments instead of thinning:
      // the particle's solid does not expand past the density at which its pressure vanishes
      // (equation_of_state.hpp zero_pressure_compression), so a separating debris cloud keeps
      // the smoothing lengths of solid fragments instead of growing them without bound
      // (docs/solver.md "SPH debris that runs"); one converted already below it is held there.
      // Nor past min_density_fraction rho0, where a vaporised particle, whose zero-pressure
      // density lies below that or does not exist, is held with no pressure.
      const double v0 = P.mass[i] / model.density0;
      const double zero_pressure = model.density0 * (1.0 + zero_pressure_compression(model.eos, P.energy[i] / v0));
      const double smallest = params.min_density_fraction * model.density0;
      const double floor = std::max(zero_pressure, smallest);
      vapour_held = smallest > zero_pressure && rho < std::min(rho_old, floor);
      rho = std::max(rho, std::min(rho_old, floor));
    }
    const double v_old = P.mass[i] / rho_old, v_new = P.mass[i] / rho, v0 = P.mass[i] / model.density0;
    const double dv = v_new - v_old, mu = rho / model.density0 - 1.0;
    if (!(rho > 0.0) || mu > model.eos.max_compression()) {
      out.error = "SPH particle " + std::to_string(i) + " compressed beyond the equation of state's range";
      return out;
    }
    // The pair heating enters as the viscous pressure q = heat / (-dV) of a compressing particle,
    // so the material update books it as the shock's entropy (temperature) exactly as the
    // elements' bulk viscosity; otherwise (expanding) it is added to the energy directly.
    double energy = P.energy[i], q = 0.0;
    if (dv < 0.0 && w.heating[i] > 0.0) q = w.heating[i] / -dv;
    else energy += w.heating[i];
    DeviatoricState st = deviatoric_state_of(P, i);
    const MaterialPointUpdate mp =
        update_material_point(model, st, d, dt, rho, mu, energy, P.pressure[i], q, dv, 0.5 * (v_old + v_new), v0);
    if (!std::isfinite(mp.eos.pressure) || !std::isfinite(st.s_rr) || !std::isfinite(st.s_rz)) {
      out.error = "non-finite stress in SPH particle " + std::to_string(i);
      return out;
    }
    store_deviatoric_state(P, i, st);
    PressureUpdate eos = mp.eos;
    if (vapour_held) {
      // Held open, the particle pushes on no one: zero pressure, and the energy update's new half
      // of the p dV work (update_pressure: E = E* - p dV / 2) taken back with it, so the energy
      // stays that of the forces' work.
      eos.energy += 0.5 * eos.pressure * dv;
      eos.pressure = 0.0;
    }
    P.pressure[i] = eos.pressure;
    // The totals pair the kinetic energy of v^{n+1/2} with the mean of the internal energies at n
    // and n+1, as the elements' ledger does (state.hpp EnergyTally::internal).
    out.totals.mass += P.mass[i];
    out.totals.momentum_z += P.mass[i] * P.vz[i];
    out.totals.kinetic += 0.5 * P.mass[i] * (P.vr[i] * P.vr[i] + P.vz[i] * P.vz[i]);
    out.totals.internal += 0.5 * (P.energy[i] + eos.energy);
    P.energy[i] = eos.energy;
    P.density[i] = rho;
    if (!P.fractured[i]) {
      // An intact particle (sph_materials.hpp) fails as its element would have: Cockcroft–Latham
      // damage from this step's plastic strain under the largest principal stress, or the
      // critical temperature at its compression (failure.hpp). Its damage is its own from here
      // on: a particle has no neighbourhood of elements to average over, and the regularised
      // value it started from is the element's (SphParticleStore::damage).
      P.damage[i] += cockcroft_latham_damage_step(model, st, eos.pressure, mp.plastic_strain_increment);
      if (const auto mode =
              material_point_failure(model, P.damage[i], mu + 1.0, P.temperature[i], eos.pressure, false)) {
        // Fractured now, as a conversion would make it (sph_coupling.cpp add_sph_particles): the
        // deviator is released (the internal energy, a scalar, is kept whole), a tension is
        // gone, and the section counts from the radius it has now.
        mark_fractured(P, i, std::abs(P.r[i] + dt * P.vr[i]));
        P.pressure[i] = std::max(P.pressure[i], 0.0);
        out.fractures.push_back({i, *mode});
      }
    }
    const PartModel& now = materials.of(P, i);  // the fractured one if it just fractured
    const double k = eos_bulk_stiffness(now.eos, mu, eos.energy / v0, P.pressure[i]);
    const double c = sound_speed(now, k, rho);
    if (!(c > 0.0 && std::isfinite(c))) {
      out.error = "SPH particle " + std::to_string(i) + " has no real sound speed";
      return out;
    }
    P.sound_speed[i] = c;
    const double h = smoothing_length(params, P, i, rho, std::abs(P.r[i] + dt * P.vr[i]));  // at x^{n+1}
    double signal = std::max(alpha, 1.0) * c + beta * w.max_mu[i];  // SphParams::courant
    if (!w.binv_rr.empty() && !P.fractured[i]) {
      // The correction stiffens the particle by up to B^-1's norm (row sums bound its eigenvalues),
      // and the wave speed with its square root.
      const double norm =
          std::max(std::abs(w.binv_rr[i]) + std::abs(w.binv_rz[i]), std::abs(w.binv_zr[i]) + std::abs(w.binv_zz[i]));
      signal *= std::sqrt(std::max(1.0, norm));
    }
    dt_next = std::min(dt_next, params.courant * h / signal);
    // Balsara's factor for the next step's viscosity (SphParams::shear_limiter), from this step's
    // rates: the signal keeps the unlimited viscosity, so the step does not grow with the factor.
    const double divergence = std::abs(d.trace), curl = std::abs(w.l_rz[i] - w.l_zr[i]);
    const double denominator = divergence + curl + 1e-4 * c / h;
    P.viscosity_factor[i] = denominator > 0.0 ? divergence / denominator : 1.0;
    // and a volume change per step of at most max_volume_strain (SphParams).
    if (d.trace != 0.0) dt_next = std::min(dt_next, params.max_volume_strain / std::abs(d.trace));
  }
  out.dt_next = dt_next;
  return out;
}

SphStep advance_sph(SphParticleStore& P, const SphMaterials& materials, const SphParams& params, SphWorkspace& w,
                    double dt) {
  SphStep out;
  out.error = calc_sph_accelerations(P, params, w);
  if (!out.error.empty()) return out;
  const int n = P.size();
  for (int i = 0; i < n; ++i) {  // v^{n-1/2} -> v^{n+1/2}
    P.vr[i] += dt * w.ar[i];
    P.vz[i] += dt * w.az[i];
  }
  out = update_sph_material(P, materials, params, w, dt);
  if (!out.error.empty()) return out;
  for (int i = 0; i < n; ++i) {  // x^{n+1} = x^n + dt v^{n+1/2}
    P.r[i] += dt * P.vr[i];
    P.z[i] += dt * P.vz[i];
    const double r_axis = sph_axis_radius(P.mass[i], P.density[i]);  // reflected at its own axis
    if (P.r[i] < r_axis) {
      P.r[i] = 2.0 * r_axis - P.r[i];
      P.vr[i] = -P.vr[i];
    }
    if (!(P.r[i] > 0.0)) {
      out.error = "SPH particle " + std::to_string(i) + " crossed the axis";
      return out;
    }
  }
  return out;
}

}  // namespace hvi
