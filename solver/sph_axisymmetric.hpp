#pragma once
// Axisymmetric SPH for a solid with strength (issue 13, first slice: the SPH core on its own, not
// yet fed by the element-to-particle conversion). Each particle is a ring about the axis; the
// formulation is the area-weighted one of Brookshaw (Proc. ASA 6, 1985) and Petschek & Libersky
// (J. Comput. Phys. 109, 76, 1993), in the Lagrangian-derived form of García-Senz, Relaño, Cabezón
// & Bravo (MNRAS 392, 346, 2009): 2D SPH in the r–z plane with the area density eta = rho r
// (mass per radian m = Int rho r dA, so m / eta is the ring's cross-section area) and the
// in-plane "area stress" r sigma. Multiplying the cylindrical momentum equation by r,
//   eta dv_r/dt = d(r s_rr)/dr + d(r s_rz)/dz - s_tt,   eta dv_z/dt = d(r s_rz)/dr + d(r s_zz)/dz
// (s = sigma = -p I + deviator, tension positive), whose divergence is discretised in the
// symmetric form, so that the pair forces are equal and opposite (axial momentum to round-off):
//   dv_i/dt = sum_j m_j [sigma_i / (rho_i^2 r_i) + sigma_j / (rho_j^2 r_j) + Pi_ij + R_ij] . grad W_ij
//             - e_r sigma_tt,i / (rho_i r_i)                                   (hoop term)
// Pi_ij: Monaghan's viscosity (Monaghan & Gingold 1983; Monaghan, Rep. Prog. Phys. 68, 1703, 2005,
// eq. 4.2) with the area density eta_ij = rho_ij r_ij; R_ij: the artificial stress against the
// tensile instability (Monaghan, J. Comput. Phys. 159, 290, 2000; Gray, Monaghan & Swift, CMAME
// 190, 6641, 2001). The velocity gradient conjugate to that force,
//   L_i = -(1 / eta_i) sum_j m_j (v_i - v_j) (x) grad W_ij,  D_tt = v_r / r,
// gives the density by continuity, d rho/dt = -rho tr D, and feeds the elements' pointwise
// material update (material_point.hpp: Jaumann rate, radial return, Mie–Grüneisen energy
// closure) unchanged. The axis r = 0 is a mirror: each particle within reach of it has a ghost at
// -r with v_r, s_rz reversed, plus a correction for what the mirror misses (sph_axisymmetric.cpp).
// LLNL/spheral's src/SPH/SolidSPHRZ.cc was read for the structure of the RZ derivatives (it uses
// the non-conservative "naive" area-mass form; nothing copied). docs/solver.md "SPH particles"
// gives the equations in full, the axis correction and the measured figures.
#include <cmath>
#include <string>
#include <vector>

#include "failure.hpp"
#include "sph_materials.hpp"
#include "sph_neighbours.hpp"
#include "sph_particles.hpp"

namespace hvi {

struct SphParams {
  double viscosity_linear = 1.0;  // Monaghan's alpha
  double viscosity_quadratic = 2.0;  // Monaghan's beta
  double artificial_stress = 0.3;  // epsilon (Gray, Monaghan & Swift 2001, section 5)
  double artificial_stress_exponent = 4.0;  // n in f_ij = (W(r_ij) / W(dp))^n
  // h = smoothing_factor * sqrt(m / (rho r)): h over the particle spacing (m / (rho r) is the
  // ring's cross-section area), i.e. h proportional to (m/rho)^(1/d) with d = 2 in the r–z plane.
  double smoothing_factor = 1.3;
  // C in dt = C h / v_sig, v_sig = alpha c + beta mu_max, the signal speed of the particle's
  // fastest approaching pair (Monaghan 1997, J. Comput. Phys. 136, 298; Price 2012, J. Comput.
  // Phys. 231, 759, section 2.8): relative, not lab-frame, speeds — a fragment in free flight is
  // not held to a smaller step by its own velocity.
  double courant = 0.3;
  // Largest volumetric strain |tr D| dt of a particle in one step. The energy update's trapezoid
  // p dV and the fractured solid's zero-pressure floor (sph_axisymmetric.cpp) are consistent with
  // the pair forces' work only for small volume changes; a particle released from ~200 GPa in one
  // step takes the force's work on its whole expansion but the p dV only down to the floor.
  // Measured on a 3.6 mm sphere at 14 km/s on the Whipple bumper: 0.1 stops "compressed beyond
  // the equation of state's range" at 0.31 us, 0.05 runs with an energy error of 7e-3 (without the
  // limit: the energy guard, 5.5% at 0.18 us); it does not bind on 4-1360 or the 7 km/s Whipple
  // (identical steps) and moves the thicker Piekutowski shots by up to 1.1 pp of residual.
  double max_volume_strain = 0.05;
  // Smallest density of fractured debris, over rho0. Mie–Grüneisen has no zero-pressure state for
  // a particle hotter than E_v = rho0 c0^2 / (Gamma0 - a) (18 MJ/kg for the aluminium here): its
  // Gamma(mu) = (Gamma0 + a mu) / (1 + mu) grows without bound as rho -> 0, so the pressure stays
  // positive however far the particle expands, and its density, smoothing length and continuity
  // rate ran away (measured: 2700 -> 1.4 kg/m3 with h = 13 mm at 14 km/s, then a collapsed step).
  // The floor is that of LS-DYNA's *CONTROL_SPH HMAX, whose default 2 caps h at twice its
  // reference value: h ~ rho^(-1/2) in the r–z plane, so rho >= rho0 / 4. It is active only where
  // the zero-pressure density lies below it, above 13 MJ/kg (aluminium: past complete
  // vaporisation, outside the fit), and a particle held there has no pressure (the voids open as at
  // the zero-pressure floor; docs/solver.md "SPH debris that runs").
  double min_density_fraction = 0.25;
  // Balsara's shear limiter (J. Comput. Phys. 121, 357, 1995, eq. 4.2): the linear term of the
  // pair's viscosity, -alpha c mu, is multiplied by (f_i + f_j) / 2, with per particle
  //   f = |div v| / (|div v| + |curl v| + 1e-4 c / h),
  // in the r–z plane div v = D_rr + D_zz + v_r / r (the hoop rate included) and curl v the hoop
  // component dv_r/dz - dv_z/dr. A shock compresses (f -> 1); shear and isochoric plastic flow
  // (tr D ~ 0: a ring stretched round the hoop contracting in its section, the debris sliding
  // along a hole's lip) are not shocks, and without the limiter the viscosity's in-plane stress
  // fractured a thin ring's particles 3–9 % before the Cockcroft–Latham strain, with it within
  // 3 % either side (tests/test_sph.cpp IntactRing...). The quadratic term beta mu^2 is left
  // whole: it is second order in the approach speed, so negligible where mu << c (the smooth
  // flows above), and it is what keeps particles from interpenetrating in a strong shock
  // (Monaghan, Annu. Rev. Astron. Astrophys. 30, 543, 1992, section 2.3), which a noisy curl at
  // a sliding interface must not switch off: with both terms limited, coarse impactor particles
  // at 7 km/s on 0.05 mm ones (the stability case tiny_elements_contact) crushed one to no real
  // sound speed after an energy error of 6.7 %. The gradient is that of the last step's
  // velocity, which is the velocity the viscosity acts on (v^{n-1/2}); a particle not stepped
  // yet has f = 1.
  bool shear_limiter = true;
  // The axis correction (sph_axisymmetric.cpp, docs/solver.md); off only to measure what it does.
  bool axis_correction = true;
  // The gradient correction of intact particles (sph_axisymmetric.cpp correction_matrices). The
  // plain sums miss part of an intact body's in-plane contraction within a kernel's reach of a
  // free surface: a thin ring stretched plastically round the hoop went into a spurious in-plane
  // tension (p = -200 MPa mid-section against the -sigma_0/3 = -98 MPa of uniaxial hoop tension)
  // and fractured from the surface inward, its outer rows at 0.35 of the Cockcroft–Latham strain;
  // corrected, every particle at 0.91–0.95 of it (tests/test_sph.cpp IntactRing...). Off in runs:
  // there the intact particles are a few folded elements' (sph_materials.hpp), lone among
  // fractured debris and element faces, where B measures that neighbourhood and not a surface
  // of their body, and on a 9 km/s Whipple run (1.02 mm, 8 of them) the correction took 24,338
  // steps with an energy error of 2.4 % against 14,890 and 1.6 % without it (docs/solver.md
  // "Intact SPH particles").
  bool gradient_correction = false;
};

// The smallest radius a ring particle of mass m per radian and density rho can have: its
// centroid cannot come closer to the axis than half its own section's size, r >= sqrt(A)/2 with
// A = m / (rho r) the section, i.e. r^3 >= m / (4 rho). For the particle of an element of size h
// on the axis (centroid h/2, section h^2) this is h/2: the element's own place. Without it a ring
// near r = 0 has an unbounded section, smoothing length and hoop rate v_r / r (docs/solver.md).
inline double sph_axis_radius(double mass, double density) { return std::cbrt(0.25 * mass / density); }

// Buffers of one step, kept between steps so the loops do not allocate once the sizes settle.
struct SphWorkspace {
  // Points: the particles, then the ghosts of those within reach of the axis.
  std::vector<int> particle;  // the particle a point is (or mirrors)
  std::vector<double> r, z, h, vr, vz;
  SphCellList cells;
  SphPairs pairs;
  // sigma / (rho^2 r), per point; times B^-T for an intact particle, so rz and zr may differ
  std::vector<double> stress_rr, stress_zz, stress_rz, stress_zr;
  std::vector<double> art_rr, art_zz, art_rz;  // R / r, per point
  std::vector<double> pair_extra_r, pair_extra_z;  // (Pi + R) . grad W per pair: their work heats
  std::vector<double> ar, az, vr_old, vz_old, heating, max_mu;  // per particle
  std::vector<double> axis_acceleration;  // the axis correction's radial acceleration, per particle
  std::vector<double> l_rr, l_rz, l_zr, l_zz;  // velocity gradient dv_a/dx_b, per particle
  // B^-1, the gradient correction of each particle (sph_axisymmetric.cpp correction_matrices):
  // the identity for fractured debris; empty while every particle is fractured
  std::vector<double> binv_rr, binv_rz, binv_zr, binv_zz;
};

// Conserved figures per radian (x 2 pi for the whole body) over the step: momentum and kinetic
// energy of v^{n+1/2}, the mean of the internal energies at n and n+1.
struct SphTotals {
  double mass = 0, momentum_z = 0, kinetic = 0, internal = 0;
};

struct SphStep {
  double dt_next = 0;  // the stable step for the state after this one
  SphTotals totals;
  // Intact particles that a failure criterion fractured in this step, and how.
  struct Fracture {
    int particle;
    FailureMode mode;
  };
  std::vector<Fracture> fractures;
  std::string error;  // non-empty: the state is no longer valid (non-finite, off the axis, ...)
};

// Smoothing lengths, pressure and sound speed from the particles' density and energy, for the
// particles from `first` on (those just made); their stable step. The density, energy, mass and
// stress must be set.
double initialise_sph(SphParticleStore& particles, const SphMaterials& materials, const SphParams& params,
                      SphWorkspace& work, int first = 0);

// The two halves of a step, so a caller that moves the particles itself (the coupled cycle,
// simulation.cpp, which adds contact forces first) can put its own kick and drift in between:
// 1. the accelerations at x^n from sigma^n, with the viscosity of v^{n-1/2}: work.ar, work.az
//    (per unit mass; the pair forces are equal and opposite), and v^{n-1/2} kept for the heating;
std::string calc_sph_accelerations(SphParticleStore& particles, const SphParams& params, SphWorkspace& work);
// 2. with the velocities now v^{n+1/2} (whatever forces made them) and the positions still x^n:
//    the heating by the viscous and artificial-stress forces, the rates on the half-step geometry
//    x^n + dt/2 v^{n+1/2}, the material update to n+1 and the next stable step (the smoothing
//    length at x^{n+1}), and the failure criteria of the intact particles (SphStep::fractures). The
//    positions are left for the caller to move.
SphStep update_sph_material(SphParticleStore& particles, const SphMaterials& materials, const SphParams& params,
                            SphWorkspace& work, double dt);

// One leapfrog step of length dt for an SPH-only body: 1, v^{n-1/2} -> v^{n+1/2}, 2, then
// x^{n+1} = x^n + dt v^{n+1/2}.
SphStep advance_sph(SphParticleStore& particles, const SphMaterials& materials, const SphParams& params,
                    SphWorkspace& work, double dt);

}  // namespace hvi
