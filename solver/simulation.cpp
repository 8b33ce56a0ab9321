#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>

#include "axisymmetric_quad.hpp"
#include "field_writer.hpp"
#include "measurements.hpp"
#include "mesher.hpp"
#include "section_svg.hpp"

namespace hvi {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Largest volumetric compression per step a live element may take (a 6.7 km/s shock spreads over
// 3-5 steps, ~0.1 per step); beyond it the element converts.
constexpr double kCrushPerStep = 0.25;

// Where the particles of a converted element go (SPEC §1: one particle, "more if a scene asks"):
// the quad mapped bilinearly from [-1, 1]^2 (element nodes at (-1,-1), (1,-1), (1,1), (-1,1)) and
// cut into n x n equal parametric cells. Each cell gives its centroid (r = Int r dA / A), its area
// and its share of the element's volume Int r dA, which is its share of the mass (the one-point
// element's density is uniform). A folded or non-convex quad, or n = 1, gives the one cell.
struct SubCell { double r, z, area, volume_fraction; };

std::vector<SubCell> sub_cells(const double r[4], const double z[4], int n, double fallback_area) {
  const QuadGeometry g = quad_geometry(r, z);
  const bool positive = g.area > 0 && g.volume > 0;
  if (n <= 1 || !positive || !quad_is_convex(r, z)) {
    const double rc = positive ? g.volume / g.area : 0.25 * (r[0] + r[1] + r[2] + r[3]);
    return {{rc, 0.25 * (z[0] + z[1] + z[2] + z[3]), g.area > 0 ? g.area : fallback_area, 1.0}};
  }
  auto map = [&](double xi, double eta, double& rr, double& zz) {
    const double N[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                         0.25 * (1 - xi) * (1 + eta)};
    rr = zz = 0;
    for (int i = 0; i < 4; ++i) { rr += N[i] * r[i]; zz += N[i] * z[i]; }
  };
  std::vector<SubCell> cells;
  double total = 0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      const double xi0 = -1 + 2.0 * a / n, xi1 = -1 + 2.0 * (a + 1) / n;
      const double eta0 = -1 + 2.0 * b / n, eta1 = -1 + 2.0 * (b + 1) / n;
      double sr[4], sz[4];
      map(xi0, eta0, sr[0], sz[0]);
      map(xi1, eta0, sr[1], sz[1]);
      map(xi1, eta1, sr[2], sz[2]);
      map(xi0, eta1, sr[3], sz[3]);
      const QuadGeometry s = quad_geometry(sr, sz);
      cells.push_back({s.volume / s.area, 0.25 * (sz[0] + sz[1] + sz[2] + sz[3]), s.area, s.volume});
      total += s.volume;
    }
  for (SubCell& c : cells) c.volume_fraction /= total;
  return cells;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}
}  // namespace

Simulation::Simulation(const Scene& scene, const RunOptions& options) : scene_(scene), options_(options) {
  viscosity_.quadratic = scene.solver.bulk_viscosity_quadratic;
  viscosity_.linear = scene.solver.bulk_viscosity_linear;
  hourglass_kappa_ = scene.solver.hourglass_coefficient;
  particle_split_ = scene.solver.particles_per_element == 9 ? 3 : scene.solver.particles_per_element == 4 ? 2 : 1;
  for (const auto& part : scene.parts) {
    PartModel m;
    m.eos = EosModel::from(part.material, part.eos);
    m.strength = StrengthModel::from(part.material, part.strength);
    m.density0 = part.material.density;
    m.shear_modulus = part.material.shear_modulus();
    m.cockcroft_latham_wc = part.material.cockcroft_latham_wc;
    m.critical_temperature = part.material.critical_temperature;
    models_.push_back(m);
  }
  initialise();
}

void Simulation::initialise() {
  const Mesh mesh = build_mesh(scene_);
  const int nn = mesh.num_nodes(), ne = mesh.num_elems();
  nodes_.resize(nn);
  elems_.resize(ne);
  for (int n = 0; n < nn; ++n) {
    nodes_.r[n] = mesh.r[n];
    nodes_.z[n] = mesh.z[n];
    nodes_.part[n] = mesh.node_part[n];
    const PartSpec& part = scene_.parts[mesh.node_part[n]];
    nodes_.vr[n] = part.velocity_r;
    nodes_.vz[n] = part.velocity_z;
  }
  // Constraints: the symmetry axis, laterally confined parts, held plate edges (SPEC §1).
  std::vector<double> part_r_max(scene_.parts.size(), 0.0);
  for (int n = 0; n < nn; ++n) part_r_max[nodes_.part[n]] = std::max(part_r_max[nodes_.part[n]], nodes_.r[n]);
  for (int n = 0; n < nn; ++n) {
    const PartSpec& part = scene_.parts[nodes_.part[n]];
    std::uint8_t c = kFreeNode;
    if (nodes_.r[n] == 0.0 || part.confine_radial) c |= kFixRadial;
    if (part.fix_outer_edge && part.shape == Shape::plate) {
      const double tol = 1e-9 * std::max(part.radius, part.thickness);
      if (nodes_.r[n] >= part_r_max[nodes_.part[n]] - tol && nodes_.z[n] >= part.front_z - tol) c |= kFixAxial;
    }
    nodes_.constraint[n] = c;
    if (c & kFixRadial) nodes_.vr[n] = 0;
    if (c & kFixAxial) nodes_.vz[n] = 0;
  }
  for (int e = 0; e < ne; ++e) {
    elems_.nodes[e] = mesh.quads[e];
    elems_.part[e] = mesh.elem_part[e];
    const PartModel& m = models_[elems_.part[e]];
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) { r[i] = nodes_.r[mesh.quads[e][i]]; z[i] = nodes_.z[mesh.quads[e][i]]; }
    const QuadGeometry g = quad_geometry(r, z);
    if (!(g.area > 0.0)) throw std::runtime_error("mesher produced an element with non-positive area");
    elems_.volume0[e] = elems_.volume[e] = g.volume;
    elems_.mass[e] = m.density0 * g.volume;
    elems_.temperature[e] = scene_.parts[elems_.part[e]].material.room_temperature;
    // Lumped mass consistent with the one-point force integration: each node carries a quarter
    // of the element's ring mass, so a uniform stress gives a uniform acceleration. (The row-sum
    // of the consistent mass, rho Int N_I r dA, does not match one-point forces near the axis:
    // a uniaxial-strain column then grows spurious shear and hourglass motion.)
    for (int i = 0; i < 4; ++i) nodes_.mass[mesh.quads[e][i]] += 0.25 * elems_.mass[e];
    const double k0 = eos_bulk_stiffness(m.eos, 0.0, 0.0, 0.0);
    elems_.sound_speed[e] = std::sqrt((k0 + 4.0 / 3.0 * m.shear_modulus) / m.density0);
  }
  node_live_elems_.assign(nn, 0);
  for (int e = 0; e < ne; ++e)
    for (int n : elems_.nodes[e]) node_live_elems_[n]++;
  converted_by_part_.assign(scene_.parts.size(), {0.0, 0.0, 0.0});
  impulse_.assign(scene_.parts.size(), PartImpulse{});
  contact_ = std::make_unique<PenaltyContact>(nodes_, elems_, static_cast<int>(scene_.parts.size()),
                                              scene_.solver.contact_penalty, scene_.solver.contact_damping,
                                              scene_.solver.contact_closing_fraction);
  ParticleContactParams pc;
  pc.penalty_scale = scene_.solver.particle_penalty;
  pc.friction = scene_.solver.friction;
  pc.damping_ratio = scene_.solver.particle_damping;
  pc.closing_fraction = scene_.solver.contact_closing_fraction;
  particle_contact_ = std::make_unique<ParticleContact>(pc);
  result_.elements = ne;
  result_.nodes = nn;
}

// --- Phase 1: element forces at x^n (internal stress divergence with hoop terms, hourglass) ---
void Simulation::calc_forces_for_elems() {
  const int ne = elems_.size();
  double* fr = nodes_.fr.data();
  double* fz = nodes_.fz.data();
  double* fhr = nodes_.fr_hourglass.data();
  double* fhz = nodes_.fz_hourglass.data();
  const double* xr = nodes_.r.data();
  const double* xz = nodes_.z.data();
  const double* vr = nodes_.vr.data();
  const double* vz = nodes_.vz.data();
  static const double h[4] = {1.0, -1.0, 1.0, -1.0};
  const bool any_dormant = dormant_count_ > 0;
  for (int e = 0; e < ne; ++e) {
    if (!elems_.alive[e] || (any_dormant && dormant_[elems_.part[e]])) continue;
    const auto& nd = elems_.nodes[e];
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) { r[i] = xr[nd[i]]; z[i] = xz[nd[i]]; }
    const QuadGeometry g = quad_geometry(r, z);
    const double rbar = g.volume / g.area;
    const double pq = elems_.pressure[e] + elems_.viscosity[e];
    const double srr = elems_.s_rr[e] - pq, szz = elems_.s_zz[e] - pq, stt = elems_.s_tt[e] - pq;
    const double srz = elems_.s_rz[e];
    // Flanagan–Belytschko viscous hourglass control, scaled by the ring radius like every force here.
    const double hr = r[0] - r[1] + r[2] - r[3], hz = z[0] - z[1] + z[2] - z[3];
    double G[4], qr = 0, qz = 0;
    for (int i = 0; i < 4; ++i) {
      G[i] = h[i] - (hr * g.br[i] + hz * g.bz[i]) / g.area;
      qr += G[i] * vr[nd[i]];
      qz += G[i] * vz[nd[i]];
    }
    const double rho = elems_.mass[e] / elems_.volume[e];
    const double chg = 0.25 * hourglass_kappa_ * rho * elems_.sound_speed[e] * std::sqrt(g.area) * rbar;
    for (int i = 0; i < 4; ++i) {
      // f_I = -Int B_I^T sigma r dA at one point: r-bar (b . sigma) plus the hoop term sigma_tt A/4.
      const double f_r = -rbar * (srr * g.br[i] + srz * g.bz[i]) - 0.25 * stt * g.area;
      const double f_z = -rbar * (srz * g.br[i] + szz * g.bz[i]);
      const double h_r = -chg * G[i] * qr, h_z = -chg * G[i] * qz;
      fr[nd[i]] += f_r + h_r;
      fz[nd[i]] += f_z + h_z;
      fhr[nd[i]] += h_r;
      fhz[nd[i]] += h_z;
    }
  }
}

void Simulation::calc_contact_forces(double dt) {
  contact_->apply(nodes_, dt);
  // After the solid contact, which zeroes the nodes' contact records. Particle stiffness uses the
  // first step, fixed: a spring whose k changed while compressed would create or destroy energy
  // (the particle force is not incremental), and a step shortened by a fast particle must not
  // stiffen every particle contact. The step is capped at twice the first (step()), so
  // omega dt <= 2 sqrt(s) stays below the explicit limit 2.
  particle_contact_->apply(particles_, nodes_, *contact_, dt, dt_first_);
  // Each force acts over the step about to be taken (advance_nodes / advance_particles use this dt).
  const auto& solid = contact_->axial_force_by_part();
  const auto& face = particle_contact_->face_axial_force_by_part();
  const auto& pair = particle_contact_->pair_axial_force_by_part();
  for (std::size_t p = 0; p < impulse_.size(); ++p) {
    if (p < solid.size()) impulse_[p].solid_contact += solid[p] * dt;
    if (p < face.size()) impulse_[p].particle_face += face[p] * dt;
    if (p < pair.size()) impulse_[p].particle_particle += pair[p] * dt;
  }
}

std::vector<PartMomentumBudget> Simulation::momentum_budget() const {
  std::vector<PartMomentumBudget> budget(scene_.parts.size());
  for (std::size_t p = 0; p < budget.size(); ++p) {
    budget[p].part = scene_.parts[p].name;
    budget[p].initial = kTwoPi * impulse_[p].initial;
    budget[p].solid_contact = kTwoPi * impulse_[p].solid_contact;
    budget[p].particle_face = kTwoPi * impulse_[p].particle_face;
    budget[p].particle_particle = kTwoPi * impulse_[p].particle_particle;
  }
  for (int n = 0; n < nodes_.size(); ++n)
    if (nodes_.mass[n] > 0.0) budget[nodes_.part[n]].final += kTwoPi * nodes_.mass[n] * nodes_.vz[n];
  for (int i = 0; i < particles_.size(); ++i) budget[particles_.part[i]].final += kTwoPi * particles_.mass[i] * particles_.vz[i];
  return budget;
}

// --- Phase 2: accelerations, constraints, velocities to n+1/2, positions to n+1, ledger ---
void Simulation::advance_nodes(double dt) {
  const int nn = nodes_.size();
  double ke = 0, pz = 0, whg = 0, wc = 0;
  const bool any_dormant = dormant_count_ > 0;
  for (int n = 0; n < nn; ++n) {
    if (!(nodes_.mass[n] > 0.0)) continue;  // no live element left around it
    if (any_dormant && dormant_[nodes_.part[n]]) continue;  // at rest, no force: nothing changes
    const double inv_m = 1.0 / nodes_.mass[n];
    double vr = nodes_.vr[n] + dt * nodes_.fr[n] * inv_m;
    double vz = nodes_.vz[n] + dt * nodes_.fz[n] * inv_m;
    const std::uint8_t c = nodes_.constraint[n];
    if (c & kFixRadial) vr = 0.0;
    if (c & kFixAxial) vz = 0.0;
    // Work of a force over the step is taken with the mean of the two half-step velocities: exactly
    // the kinetic-energy change leapfrog gives it (with v^{n+1/2} alone, a stiff penalty force
    // would show a first-order ledger error of F^2 dt^2 / 2m per step).
    const double vr_mean = 0.5 * (vr + nodes_.vr[n]), vz_mean = 0.5 * (vz + nodes_.vz[n]);
    nodes_.vr[n] = vr;
    nodes_.vz[n] = vz;
    nodes_.r[n] += dt * vr;
    nodes_.z[n] += dt * vz;
    ke += nodes_.mass[n] * (vr * vr + vz * vz);
    pz += nodes_.mass[n] * vz;
    whg -= nodes_.fr_hourglass[n] * vr_mean + nodes_.fz_hourglass[n] * vz_mean;
    wc -= nodes_.fr_contact[n] * vr_mean + nodes_.fz_contact[n] * vz_mean;
    nodes_.fr[n] = nodes_.fz[n] = 0.0;
    nodes_.fr_hourglass[n] = nodes_.fz_hourglass[n] = 0.0;
  }
  kinetic_ = 0.5 * ke;
  momentum_z_ = pz;
  hourglass_work_ += whg * dt;
  contact_work_ += wc * dt;
}

void Simulation::advance_particles(double dt) {
  // Particles move ballistically between contacts (leapfrog, like the nodes). A ring that reaches
  // the axis passes through it as its mirror image: r -> -r, v_r -> -v_r.
  double ke = 0, pz = 0, wc = 0;
  ParticleStore& P = particles_;
  for (int i = 0; i < P.size(); ++i) {
    const double inv_m = 1.0 / P.mass[i];
    const double vr = P.vr[i] + dt * P.fr[i] * inv_m;
    const double vz = P.vz[i] + dt * P.fz[i] * inv_m;
    wc -= P.fr[i] * 0.5 * (vr + P.vr[i]) + P.fz[i] * 0.5 * (vz + P.vz[i]);
    P.vr[i] = vr;
    P.vz[i] = vz;
    P.r[i] += dt * vr;
    P.z[i] += dt * vz;
    if (P.r[i] < 0.0) { P.r[i] = -P.r[i]; P.vr[i] = -P.vr[i]; }
    ke += P.mass[i] * (vr * vr + vz * vz);
    pz += P.mass[i] * vz;
    P.fr[i] = P.fz[i] = 0.0;
  }
  kinetic_ += 0.5 * ke;
  momentum_z_ += pz;
  contact_work_ += wc * dt;
  particle_contact_work_ += wc * dt;
}

void Simulation::convert_failed_elems() {
  if (failed_.empty()) return;
  ParticleStore& P = particles_;
  for (std::size_t k = 0; k < failed_.size(); ++k) {
    const int e = failed_[k];
    if (!elems_.alive[e]) continue;
    const auto& nd = elems_.nodes[e];
    const double m = elems_.mass[e];
    const double share = 0.25 * m;  // each node's share of the element's ring mass (initialise())
    // The particle takes the element's share of each node's momentum: its velocity is the mean of
    // the four node velocities, and momentum is conserved exactly. The kinetic energy the shares
    // had beyond that of the mean velocity is booked as "eroded" (SPEC §1 energy ledger).
    double vr = 0, vz = 0, ke_shares = 0;
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) {
      const int n = nd[i];
      vr += 0.25 * nodes_.vr[n];
      vz += 0.25 * nodes_.vz[n];
      ke_shares += 0.5 * share * (nodes_.vr[n] * nodes_.vr[n] + nodes_.vz[n] * nodes_.vz[n]);
      r[i] = nodes_.r[n];
      z[i] = nodes_.z[n];
    }
    const double ke_particle = 0.5 * m * (vr * vr + vz * vz);  // every particle of it moves at (vr, vz)
    eroded_ += ke_shares - ke_particle;
    kinetic_ += ke_particle - ke_shares;
    internal_end_of_step_ -= elems_.energy[e];
    internal_ -= elems_.energy[e];
    particle_energy_ += elems_.energy[e];

    const double r_mean = 0.25 * (r[0] + r[1] + r[2] + r[3]);
    const double fallback_area = elems_.volume0[e] / std::max(r_mean, 1e-12);  // a folded cell's size
    const std::vector<SubCell> cells = sub_cells(r, z, particle_split_, fallback_area);
    double element_area = 0;
    for (const SubCell& c : cells) {
      P.r.push_back(c.r);
      P.z.push_back(c.z);
      P.vr.push_back(vr);
      P.vz.push_back(vz);
      P.fr.push_back(0.0);
      P.fz.push_back(0.0);
      P.mass.push_back(m * c.volume_fraction);
      // Nominal contact radius: half the cell's equivalent size sqrt(A), the largest disc that fits
      // the cell it came from. It starts at zero ("to be fitted"): the particle contact fits it to
      // the free space around it and lets it grow back to nominal (particle_contact.hpp).
      P.nominal_radius.push_back(0.5 * std::sqrt(c.area));
      P.radius.push_back(0.0);
      P.energy.push_back(elems_.energy[e] * c.volume_fraction);
      P.temperature.push_back(elems_.temperature[e]);
      P.part.push_back(elems_.part[e]);
      P.mode.push_back(failed_mode_[k]);
      P.element.push_back(e);
      element_area += c.area;
    }

    elems_.alive[e] = 0;
    double rc = 0, zc = 0;
    for (const SubCell& c : cells) { rc += c.volume_fraction * c.r; zc += c.volume_fraction * c.z; }
    particle_contact_->note_new_faces(rc, zc, 2.0 * std::sqrt(element_area));
    converted_by_part_[elems_.part[e]][static_cast<int>(failed_mode_[k])] += m;
    ++result_.converted_elements;
    if (failed_mode_[k] == FailureMode::none) ++result_.converted_by_distortion;
    for (int n : nd) {
      nodes_.mass[n] -= share;
      if (--node_live_elems_[n] == 0) {
        // A node with no element left carries nothing: its momentum went to the particles.
        nodes_.mass[n] = 0.0;
        nodes_.vr[n] = nodes_.vz[n] = 0.0;
      }
    }
  }
  failed_.clear();
  failed_mode_.clear();
  contact_->rebuild_surfaces(nodes_, elems_);
}

void Simulation::convert_elements(const std::vector<int>& elements) {
  for (int e : elements) {
    failed_.push_back(e);
    failed_mode_.push_back(FailureMode::none);
  }
  convert_failed_elems();
}

double Simulation::converted_mass(int part, FailureMode mode) const {
  return converted_by_part_[part][static_cast<int>(mode)];
}

// --- Phase 3: element rates on the half-step geometry, stress, EOS, energy, stable step ---
double Simulation::update_elems(double dt) {
  const int ne = elems_.size();
  const double* xr = nodes_.r.data();
  const double* xz = nodes_.z.data();
  const double* vr = nodes_.vr.data();
  const double* vz = nodes_.vz.data();
  double dt_min = std::numeric_limits<double>::max();
  double internal = 0;
  const bool failure = scene_.solver.failure;
  const bool any_dormant = dormant_count_ > 0;
  for (int e = 0; e < ne; ++e) {
    if (!elems_.alive[e]) continue;
    if (any_dormant && dormant_[elems_.part[e]]) { skipped_element_cycles_ += 1; continue; }
    element_cycles_ += 1;
    const auto& nd = elems_.nodes[e];
    const PartModel& model = models_[elems_.part[e]];
    double r[4], z[4], rh[4], zh[4], ur[4], uz[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = xr[nd[i]]; z[i] = xz[nd[i]]; ur[i] = vr[nd[i]]; uz[i] = vz[nd[i]];
      rh[i] = r[i] - 0.5 * dt * ur[i];
      zh[i] = z[i] - 0.5 * dt * uz[i];
    }
    const QuadGeometry gh = quad_geometry(rh, zh);
    const QuadGeometry gn = quad_geometry(r, z);
    if (!(gn.area > 0.0 && gn.volume > 0.0) || !quad_is_convex(r, z)) {
      if (failure) {
        // A folded element cannot be integrated: it leaves the mesh as a particle with the state
        // it had (issue 6: conversion rather than a crash), counted apart from real failures.
        failed_.push_back(e);
        failed_mode_.push_back(FailureMode::none);
        ++result_.converted_folded;
        internal += elems_.energy[e];
        continue;
      }
      failure_ = "element " + std::to_string(e) + " of part '" + scene_.parts[elems_.part[e]].name +
                 "' inverted (a corner folded)" + format(" at r = %.3f mm, z = %.3f mm", 250.0 * (r[0] + r[1] + r[2] + r[3]),
                                       250.0 * (z[0] + z[1] + z[2] + z[3]));
      return -1.0;
    }
    // Rate of deformation D and in-plane spin on the half-step geometry.
    double brvr = 0, bzvz = 0, bzvr = 0, brvz = 0, sum_vr = 0;
    for (int i = 0; i < 4; ++i) {
      brvr += gh.br[i] * ur[i];
      bzvz += gh.bz[i] * uz[i];
      bzvr += gh.bz[i] * ur[i];
      brvz += gh.br[i] * uz[i];
      sum_vr += ur[i];
    }
    const double inv_a = 1.0 / gh.area;
    const double d_rr = brvr * inv_a, d_zz = bzvz * inv_a;
    const double d_rz = 0.5 * (bzvr + brvz) * inv_a;
    const double d_tt = 0.25 * sum_vr * gh.area / gh.volume;  // v_r / r at the centroid
    const double spin = 0.5 * (brvz - bzvr) * inv_a;
    const double trace = d_rr + d_zz + d_tt;

    if (failure && -trace * dt > kCrushPerStep) {
      // Crushed by a large fraction of its volume in one step: no longer a continuum element
      // (its viscosity would explode); it converts like a folded one (issue 6).
      failed_.push_back(e);
      failed_mode_.push_back(FailureMode::none);
      ++result_.converted_crushed;
      internal += elems_.energy[e];
      continue;
    }
    const double v_old = elems_.volume[e], v_new = gn.volume, v0 = elems_.volume0[e];
    const double dv = v_new - v_old;
    const double rho = elems_.mass[e] / v_new;
    const double mu = v0 / v_new - 1.0;
    if (mu > model.eos.max_compression()) {
      failure_ = "element " + std::to_string(e) + " compressed beyond the equation of state's range" +
                 format(" (mu = %.3f)", mu);
      return -1.0;
    }
    const double length = quad_length(r, z, gn.area);
    const double q = bulk_viscosity(viscosity_, rho, length, elems_.sound_speed[e], trace);

    DeviatoricState st{elems_.s_rr[e], elems_.s_zz[e], elems_.s_tt[e], elems_.s_rz[e], elems_.plastic_strain[e],
                       elems_.temperature[e]};
    const double s_rr0 = st.s_rr, s_zz0 = st.s_zz, s_tt0 = st.s_tt, s_rz0 = st.s_rz;
    const double plastic_strain_old = st.plastic_strain;
    update_deviatoric_stress(model.strength, st, d_rr, d_zz, d_tt, d_rz, spin, dt, rho);
    // Deviatoric work with the mid-step stress (elastic and plastic), on the half-step volume.
    const double dev_power = 0.5 * ((s_rr0 + st.s_rr) * d_rr + (s_zz0 + st.s_zz) * d_zz + (s_tt0 + st.s_tt) * d_tt +
                                    2.0 * (s_rz0 + st.s_rz) * d_rz);
    const double e_star = elems_.energy[e] + gh.volume * dev_power * dt - 0.5 * elems_.pressure[e] * dv - q * dv;
    const PressureUpdate pu = update_pressure(model.eos, mu, e_star, dv, v0);
    if (!std::isfinite(pu.pressure) || !std::isfinite(st.s_rr) || !std::isfinite(st.s_rz)) {
      failure_ = "non-finite stress in element " + std::to_string(e);
      return -1.0;
    }
    elems_.s_rr[e] = st.s_rr; elems_.s_zz[e] = st.s_zz; elems_.s_tt[e] = st.s_tt; elems_.s_rz[e] = st.s_rz;
    elems_.plastic_strain[e] = st.plastic_strain;
    elems_.temperature[e] = st.temperature;
    elems_.pressure[e] = pu.pressure;
    elems_.energy[e] = pu.energy;
    elems_.viscosity[e] = q;
    elems_.volume[e] = v_new;
    internal += pu.energy;

    if (failure) {
      // Cockcroft–Latham: omega += max(sigma_I, 0) dp / Wc, sigma_I the largest principal stress
      // (the in-plane pair or the hoop stress); temperature: T >= Tc. First one wins (SPEC §1).
      const double dp = st.plastic_strain - plastic_strain_old;
      if (dp > 0.0 && model.cockcroft_latham_wc > 0.0) {
        const double srr = st.s_rr - pu.pressure, szz = st.s_zz - pu.pressure, stt = st.s_tt - pu.pressure;
        const double centre = 0.5 * (srr + szz), half = 0.5 * (srr - szz);
        const double s1 = std::max(centre + std::sqrt(half * half + st.s_rz * st.s_rz), stt);
        if (s1 > 0.0) elems_.damage[e] += s1 * dp / model.cockcroft_latham_wc;
      }
      if (elems_.damage[e] >= 1.0) {
        failed_.push_back(e);
        failed_mode_.push_back(FailureMode::cockcroft_latham);
      } else if (st.temperature >= model.critical_temperature) {
        failed_.push_back(e);
        failed_mode_.push_back(FailureMode::temperature);
      }
    }

    const double k = eos_bulk_stiffness(model.eos, mu, pu.energy / v0, pu.pressure);
    const double c = std::sqrt(k / model.density0 + 4.0 / 3.0 * model.shear_modulus / rho);
    if (!(c > 0.0 && std::isfinite(c))) {
      // No wave speed: the EOS tangent went negative (the Steinberg fit is past the maximum of A(mu),
      // which only a crushed element reaches; issue 6 stability case tiny_elements_contact_20_km_s).
      // A NaN speed would poison the next step's hourglass force, viscosity and time step, so the
      // element converts like a crushed one, or the run stops.
      if (failure) {
        if (failed_.empty() || failed_.back() != e) {  // not already failing by a criterion this step
          failed_.push_back(e);
          failed_mode_.push_back(FailureMode::none);
          ++result_.converted_no_sound_speed;
        }
        continue;
      }
      failure_ = "element " + std::to_string(e) + " has no real sound speed" + format(" (mu = %.3f)", mu) +
                 ": outside the equation of state's range";
      return -1.0;
    }
    elems_.sound_speed[e] = c;
    const double dt_e = element_time_step(viscosity_, length, c, trace);
    if (failure && dt_e < erosion_dt_) {
      // An element crushed so far that its own step would stall the run leaves the mesh as a
      // particle (LS-DYNA's TSMIN erosion; issue 6), counted with the distortion conversions.
      if (failed_.empty() || failed_.back() != e) {  // not already failing by a criterion this step
        failed_.push_back(e);
        failed_mode_.push_back(FailureMode::none);
        ++result_.converted_small_step;
      }
      continue;
    }
    dt_min = std::min(dt_min, dt_e);
  }
  // Kinetic energy is known at n+1/2, internal energy at n+1: the ledger pairs it with the
  // mean of the internal energies at n and n+1 (otherwise a phase error of dt/2 times the power).
  internal_ = 0.5 * (internal_end_of_step_ + internal);
  internal_end_of_step_ = internal;
  return dt_min;
}

double Simulation::initial_time_step() {
  double dt_min = std::numeric_limits<double>::max();
  for (int e = 0; e < elems_.size(); ++e) {
    double r[4], z[4];
    for (int i = 0; i < 4; ++i) { r[i] = nodes_.r[elems_.nodes[e][i]]; z[i] = nodes_.z[elems_.nodes[e][i]]; }
    const QuadGeometry g = quad_geometry(r, z);
    dt_min = std::min(dt_min, element_time_step(viscosity_, quad_length(r, z, g.area), elems_.sound_speed[e], 0.0));
  }
  return dt_min;
}

EnergyLedger Simulation::ledger() const {
  // Full-body joules: the loops sum per radian.
  return {kTwoPi * kinetic_, kTwoPi * (internal_ + particle_energy_), kTwoPi * hourglass_work_, kTwoPi * contact_work_,
          kTwoPi * eroded_};
}

void Simulation::record_history(double t, double dt) {
  HistorySample s;
  s.time = t;
  s.dt = dt;
  s.energy = ledger();
  s.momentum_z = kTwoPi * momentum_z_;
  result_.history.push_back(s);
}

void Simulation::write_snapshot(double t) {
  if (writer_) {
    const int ne = elems_.size();
    std::vector<double> vm(ne), rho(ne);
    std::vector<int> alive(elems_.alive.begin(), elems_.alive.end());
    for (int e = 0; e < ne; ++e) {
      vm[e] = von_mises(elems_.s_rr[e], elems_.s_zz[e], elems_.s_tt[e], elems_.s_rz[e]);
      rho[e] = elems_.mass[e] / elems_.volume[e];
    }
    std::vector<int> mode(particles_.mode.size());
    for (std::size_t i = 0; i < mode.size(); ++i) mode[i] = static_cast<int>(particles_.mode[i]);
    SnapshotView view;
    view.time = t;
    view.num_nodes = nodes_.size();
    view.r = nodes_.r.data(); view.z = nodes_.z.data();
    view.vr = nodes_.vr.data(); view.vz = nodes_.vz.data();
    view.num_elems = ne;
    view.connectivity = elems_.nodes.front().data();
    view.alive = alive.data();
    view.element_fields = {{"pressure_pa", elems_.pressure.data()},
                           {"von_mises_pa", vm.data()},
                           {"plastic_strain", elems_.plastic_strain.data()},
                           {"temperature_k", elems_.temperature.data()},
                           {"damage", elems_.damage.data()},
                           {"density_kg_m3", rho.data()}};
    const ParticleStore& P = particles_;
    view.num_particles = P.size();
    if (P.size() > 0) {
      view.particle_r = P.r.data(); view.particle_z = P.z.data();
      view.particle_vr = P.vr.data(); view.particle_vz = P.vz.data();
      view.particle_radius = P.radius.data(); view.particle_mass = P.mass.data();
      view.particle_part = P.part.data(); view.particle_mode = mode.data();
      view.particle_temperature = P.temperature.data();
    }
    writer_->write_snapshot(view);
  }
  if (!options_.output_dir.empty() && scene_.output.pictures) write_picture(t);
}

SectionView Simulation::section_view(double t) const {
  SectionView v;
  v.time_us = (t - t_impact_) * 1e6;
  v.title = scene_.name;
  for (const auto& p : scene_.parts) v.part_names.push_back(p.name);
  v.num_nodes = nodes_.size();
  v.r = nodes_.r.data(); v.z = nodes_.z.data();
  v.num_elems = elems_.size();
  v.connectivity = elems_.nodes.front().data();
  v.alive = elems_.alive.data();
  v.elem_part = elems_.part.data();
  v.num_particles = particles_.size();
  v.particle_r = particles_.r.data(); v.particle_z = particles_.z.data();
  v.particle_radius = particles_.radius.data();
  v.particle_part = particles_.part.data();
  return v;
}

void Simulation::write_picture(double t) {
  // The r–z section mirrored to a side view, like the flash radiographs of the experiments.
  const double t_us = (t - t_impact_) * 1e6;
  char name[64];
  std::snprintf(name, sizeof name, "section_%02d_%+.1fus.svg", picture_count_++, t_us);
  write_section_svg(section_view(t), (std::filesystem::path(options_.output_dir) / name).string());
}

void Simulation::begin() {
  wall_start_ = Clock::now();
  const SolverSpec& sp = scene_.solver;
  // Time origin: SPEC §3 measures from first contact; the projectile starts `gap` above the target.
  if (scene_.time.relative_to_impact) {
    const PartSpec& projectile = scene_.parts.front();
    t_impact_ = scene_.projectile_gap / std::hypot(projectile.velocity_r, projectile.velocity_z);
  }
  t_end_ = t_impact_ + scene_.time.end;
  for (double s : scene_.time.snapshots) snapshot_times_.push_back(std::max(0.0, t_impact_ + s));
  std::sort(snapshot_times_.begin(), snapshot_times_.end());

  if (!options_.output_dir.empty()) std::filesystem::create_directories(options_.output_dir);
  if (!options_.output_dir.empty() && scene_.output.hdf5) {
    result_.hdf5_path = (std::filesystem::path(options_.output_dir) / "run.h5").string();
    writer_ = std::make_unique<FieldWriter>(result_.hdf5_path, elems_.part.data(), elems_.size());
  }
  double ke = 0, pz = 0;
  for (PartImpulse& p : impulse_) p = PartImpulse{};
  for (int n = 0; n < nodes_.size(); ++n) {
    ke += nodes_.mass[n] * (nodes_.vr[n] * nodes_.vr[n] + nodes_.vz[n] * nodes_.vz[n]);
    pz += nodes_.mass[n] * nodes_.vz[n];
    impulse_[nodes_.part[n]].initial += nodes_.mass[n] * nodes_.vz[n];
  }
  kinetic_ = 0.5 * ke;
  momentum_z_ = pz;
  result_.initial_energy = ledger();
  if (scene_.classify.enabled) outcome_ = std::make_unique<OutcomeMonitor>(*this);
  energy0_ = result_.initial_energy.total();
  momentum0_ = kTwoPi * momentum_z_;

  dt_ = std::min(sp.cfl_safety * initial_time_step(), contact_->time_step_limit(nodes_, sp.contact_closing_fraction));
  dt_first_ = min_dt_ = dt_;
  init_dormant_parts();
  erosion_dt_ = sp.erosion_dt_ratio * initial_time_step();
  record_history(t_, dt_);
  write_due_snapshots();
  last_progress_ = loop_start_ = Clock::now();
}

void Simulation::init_dormant_parts() {
  const int np = static_cast<int>(scene_.parts.size());
  dormant_.assign(np, 0);
  dormant_box_.assign(np, {1e300, -1e300, 1e300, -1e300});
  dormant_count_ = 0;
  if (!scene_.solver.dormant_parts) return;
  // Candidates: parts whose every node is at rest (the initial stress is zero everywhere).
  std::vector<char> moving(np, 0);
  for (int n = 0; n < nodes_.size(); ++n) {
    const int p = nodes_.part[n];
    if (nodes_.vr[n] != 0.0 || nodes_.vz[n] != 0.0) moving[p] = 1;
    DormantPart& b = dormant_box_[p];
    b.r0 = std::min(b.r0, nodes_.r[n]); b.r1 = std::max(b.r1, nodes_.r[n]);
    b.z0 = std::min(b.z0, nodes_.z[n]); b.z1 = std::max(b.z1, nodes_.z[n]);
  }
  for (int p = 0; p < np; ++p) {
    if (moving[p]) continue;
    dormant_[p] = 1;
    ++dormant_count_;
  }
  wake_dormant_parts();  // a part already within reach (the target under a projectile 0.05 mm away)
}

void Simulation::wake_dormant_parts() {
  // Reach: what the fastest material can close in the next few steps, plus two elements, so the
  // part is awake (integrated, its surfaces loaded) well before any contact force can act on it.
  double v_max = 0;
  for (int n = 0; n < nodes_.size(); ++n)
    if (!dormant_[nodes_.part[n]]) v_max = std::max(v_max, std::hypot(nodes_.vr[n], nodes_.vz[n]));
  for (int i = 0; i < particles_.size(); ++i) v_max = std::max(v_max, std::hypot(particles_.vr[i], particles_.vz[i]));
  const double reach = 10.0 * v_max * 2.0 * dt_first_ + 2.0 * scene_.mesh.size + 1e-6;
  for (int p = 0; p < static_cast<int>(dormant_.size()); ++p) {
    if (!dormant_[p]) continue;
    const DormantPart& b = dormant_box_[p];
    auto near = [&](double r, double z) {
      return r > b.r0 - reach && r < b.r1 + reach && z > b.z0 - reach && z < b.z1 + reach;
    };
    bool wake = false;
    for (int n = 0; n < nodes_.size() && !wake; ++n)
      if (nodes_.part[n] != p && !dormant_[nodes_.part[n]] && nodes_.mass[n] > 0.0 && near(nodes_.r[n], nodes_.z[n])) wake = true;
    for (int i = 0; i < particles_.size() && !wake; ++i)
      if (near(particles_.r[i], particles_.z[i])) wake = true;
    if (!wake) continue;
    dormant_[p] = 0;
    --dormant_count_;
    // Its elements join this step's update (at rest: unchanged) and so the next step's size.
    result_.notes.push_back(scene_.parts[p].name + format(" dormant until t = %.3f us after impact", (t_ - t_impact_) * 1e6));
  }
}

void Simulation::write_due_snapshots() {
  while (next_snapshot_ < snapshot_times_.size() && snapshot_times_[next_snapshot_] <= t_ * (1 + 1e-12)) {
    write_snapshot(t_);
    ++next_snapshot_;
  }
}

void Simulation::fail(std::string reason) {
  result_.status = "error";
  result_.error = std::move(reason);
}

// One cycle (LULESH's LagrangeLeapFrog): forces, nodes, elements, then the next step's size and
// the guards. Returns false when the run has ended (end time reached or an error).
bool Simulation::step() {
  const SolverSpec& sp = scene_.solver;
  if (result_.status != "ok" || !early_stop_.empty() || t_ >= t_end_ * (1.0 - 1e-12)) return false;
  const double dt = std::min(dt_, t_end_ - t_);
  calc_forces_for_elems();
  calc_contact_forces(dt);
  advance_nodes(dt);
  advance_particles(dt);
  t_ += dt;
  ++steps_;
  if (dormant_count_ > 0) wake_dormant_parts();
  const double dt_elem = update_elems(dt);
  if (dt_elem < 0.0) { fail(failure_); return false; }
  convert_failed_elems();

  // Time-step control: the stiffest element and the contact closing-speed limits (SPEC §1, §9).
  const double dt_elements = sp.cfl_safety * dt_elem;
  const double dt_solid_contact = contact_->time_step_limit(nodes_, sp.contact_closing_fraction);
  const double dt_particles = particle_contact_->time_step_limit();
  const double dt_next = std::min({dt_elements, dt_solid_contact, dt_particles});
  if (!(dt_next > 0.0) || std::isnan(dt_next)) { fail("time step is not finite"); return false; }
  if (dt_next < sp.dt_collapse_ratio * dt_first_) {
    const char* by = dt_next == dt_elements ? "an element" : dt_next == dt_solid_contact ? "solid contact closing speed"
                                                                                         : "particle contact closing speed";
    fail(format("time step collapsed to %.3g s (%.3g of the first step), limited by ", dt_next, dt_next / dt_first_) + by);
    return false;
  }
  // Once the limiting element converts, or only particles in free flight remain, the step may grow
  // back, but never beyond twice the first (the particle springs' stability bound, above).
  dt_ = std::min(dt_next, 2.0 * dt_first_);
  min_dt_ = std::min(min_dt_, dt_);
  // Energy monitoring: a run whose ledger stops balancing is stopped, never reported.
  const double e_now = ledger().total();
  const double err = std::abs(e_now - energy0_) / (energy0_ > 0 ? energy0_ : 1.0);
  if (!std::isfinite(e_now)) { fail("non-finite energy"); return false; }
  // Penalty contact stores energy while nodes overlap; net work *done by* contact (negative
  // absorbed energy) beyond the limit means contact is creating energy: unstable, not physics.
  if (-contact_work_ * kTwoPi > sp.energy_error_limit * (energy0_ > 0 ? energy0_ : 1.0)) {
    // Say which setting to change: a spring k = s m*/dt^2 rings at omega dt = sqrt(s); with the
    // elements' own omega dt = 2 cfl_safety the explicit bound (omega dt)^2 <= 4 leaves s < 4 - 4 f^2.
    fail(format("contact created energy (%.3g of the initial energy): unstable contact (solver.contact_penalty %.3g, "
                "particle_penalty %.3g",
                -contact_work_ * kTwoPi / energy0_, sp.contact_penalty, sp.particle_penalty) +
         format("; with cfl_safety %.2g a penalty is stable only below about %.2g)", sp.cfl_safety,
                4.0 - 4.0 * sp.cfl_safety * sp.cfl_safety));
    return false;
  }
  if (err > sp.energy_error_limit) {
    fail(format("energy error %.3g exceeds its limit %.3g", err, sp.energy_error_limit));
    return false;
  }
  if (t_ >= next_history_) { record_history(t_, dt_); next_history_ = t_ + scene_.time.history_interval; }
  write_due_snapshots();
  if (steps_ >= sp.max_steps) { fail("reached solver.max_steps"); return false; }
  if (outcome_ && t_ >= next_outcome_check_) {
    next_outcome_check_ = t_ + scene_.classify.check_interval;
    early_stop_ = outcome_->check(*this);
    if (!early_stop_.empty()) return false;
  }
  if (options_.cancelled && options_.cancelled()) {
    fail("cancelled");
    cancelled_ = true;
    return false;
  }
  if (options_.progress && Clock::now() - last_progress_ > std::chrono::seconds(2)) {
    options_.progress(t_ - t_impact_, t_end_ - t_impact_);
    last_progress_ = Clock::now();
  }
  return true;
}

RunResult Simulation::finish() {
  const double loop_s = std::chrono::duration<double>(Clock::now() - loop_start_).count();
  result_.stop_reason = cancelled_ ? "cancelled" : result_.status != "ok" ? "error" : early_stop_.empty() ? "end_time" : early_stop_;
  if (outcome_) {
    if (result_.status == "ok") {
      if (early_stop_.empty()) outcome_->check(*this);  // the final state counts too
      result_.outcome = outcome_->outcome();
      result_.evidence = outcome_->evidence();
    } else {
      result_.outcome = "error";  // an untrustworthy run is never a physical outcome (SPEC §5)
    }
  }
  record_history(t_, dt_);
  result_.steps = steps_;
  result_.particles = particles_.size();
  result_.time = t_;
  result_.final_dt = dt_;
  result_.min_dt = min_dt_;
  result_.final_energy = ledger();
  const double scale = energy0_ > 0 ? energy0_ : 1.0;
  result_.energy_error = std::abs(result_.final_energy.total() - energy0_) / scale;
  const double pz = kTwoPi * momentum_z_;
  result_.momentum_error = momentum0_ != 0.0 ? std::abs(pz - momentum0_) / std::abs(momentum0_) : std::abs(pz);
  result_.hourglass_fraction =
      result_.final_energy.internal > 0 ? result_.final_energy.hourglass / result_.final_energy.internal : 0.0;
  if (result_.hourglass_fraction > 0.05)
    result_.warnings.push_back(format("hourglass energy is %.1f%% of internal energy", 100 * result_.hourglass_fraction));
  result_.skipped_element_cycles_fraction =
      skipped_element_cycles_ + element_cycles_ > 0 ? skipped_element_cycles_ / (skipped_element_cycles_ + element_cycles_) : 0.0;
  result_.us_per_element_cycle = steps_ > 0 && elems_.size() > 0 ? 1e6 * loop_s / (double(steps_) * elems_.size()) : 0;
  if (result_.status == "ok") result_.measurements = measure(*this);
  result_.momentum_budget = momentum_budget();
  if (writer_) {
    // An unstable run keeps its last state for diagnosis; it is still never a result.
    if (result_.status != "ok" || next_snapshot_ < snapshot_times_.size()) write_snapshot(t_);
    writer_->write_history(result_.history);
    writer_->close();
    writer_.reset();
  }
  result_.wall_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  return result_;
}

RunResult Simulation::run() {
  begin();
  while (step()) {
  }
  return finish();
}

RunResult run(const Scene& scene, const RunOptions& options) {
  try {
    Simulation sim(scene, options);
    return sim.run();
  } catch (const std::exception& ex) {
    RunResult r;
    r.status = "error";
    r.error = ex.what();
    r.stop_reason = "error";
    return r;
  }
}

}  // namespace hvi
