#pragma once
// The hypoelastic deviatoric update of strength.hpp for the 3D deviator (issue 15): the Jaumann
// rotation over the step about the spin axis, the elastic increment, then the same radial return
// as the axisymmetric path.
#include <cmath>

#include "hexahedron.hpp"
#include "strength.hpp"

namespace hvi {

// Rotates the deviator by R s R^T, R the rotation about the spin axis w/|w| by the angle
// atan(|w| dt) (Rodrigues' formula). This is the axisymmetric path's rational turn
// (strength.hpp) for any axis: for a spin in one plane it gives the same rotation, and R is
// exactly orthogonal, so the rotation never changes the stress magnitude.
inline void rotate_deviator(DeviatoricState3& st, double w_x, double w_y, double w_z, double dt) {
  const double w = std::sqrt(w_x * w_x + w_y * w_y + w_z * w_z);
  if (!(w * dt > 0.0)) return;
  const double t = w * dt, inv_norm = 1.0 / std::sqrt(1.0 + t * t);
  const double sin_a = t * inv_norm, one_minus_cos = 1.0 - inv_norm;
  const double n[3] = {w_x / w, w_y / w, w_z / w};
  // R = I + sin K + (1 - cos) K^2, K the cross-product matrix of n (K^2 = n n^T - I).
  double R[3][3];
  const double K[3][3] = {{0, -n[2], n[1]}, {n[2], 0, -n[0]}, {-n[1], n[0], 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R[i][j] = (i == j ? 1.0 : 0.0) + sin_a * K[i][j] + one_minus_cos * (n[i] * n[j] - (i == j ? 1.0 : 0.0));
  const double S[3][3] = {{st.s_xx, st.s_xy, st.s_zx}, {st.s_xy, st.s_yy, st.s_yz}, {st.s_zx, st.s_yz, st.s_zz}};
  double RS[3][3] = {}, out[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) RS[i][j] += R[i][k] * S[k][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[i][j] += RS[i][k] * R[j][k];
  st.s_xx = out[0][0];
  st.s_yy = out[1][1];
  st.s_zz = out[2][2];
  st.s_xy = 0.5 * (out[0][1] + out[1][0]);
  st.s_yz = 0.5 * (out[1][2] + out[2][1]);
  st.s_zx = 0.5 * (out[2][0] + out[0][2]);
}

// One step of the 3D deviatoric stress for the rate d: rotation, 2G times the deviatoric rate,
// radial return. Returns dp.
inline double update_deviatoric_stress(const StrengthModel& model, DeviatoricState3& st, const RateOfDeformation3& d,
                                       double dt, double density) {
  rotate_deviator(st, d.w_x, d.w_y, d.w_z, dt);
  const double mean = d.trace / 3.0;
  const double g2dt = 2.0 * model.shear_modulus * dt;
  st.s_xx += g2dt * (d.d_xx - mean);
  st.s_yy += g2dt * (d.d_yy - mean);
  st.s_zz += g2dt * (d.d_zz - mean);
  st.s_xy += g2dt * d.d_xy;
  st.s_yz += g2dt * d.d_yz;
  st.s_zx += g2dt * d.d_zx;
  return radial_return(model, st, dt, density);
}

// The deviatoric power s : D with the mid-step stress.
inline double deviatoric_power(const DeviatoricState3& s0, const DeviatoricState3& s1, const RateOfDeformation3& d) {
  return 0.5 * ((s0.s_xx + s1.s_xx) * d.d_xx + (s0.s_yy + s1.s_yy) * d.d_yy + (s0.s_zz + s1.s_zz) * d.d_zz +
                2.0 * ((s0.s_xy + s1.s_xy) * d.d_xy + (s0.s_yz + s1.s_yz) * d.d_yz + (s0.s_zx + s1.s_zx) * d.d_zx));
}

}  // namespace hvi
