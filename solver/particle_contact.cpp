#include "particle_contact.hpp"

#include <algorithm>
#include <cmath>

namespace hvi {

namespace {

// A particle with no free space at all still gets a small radius, so it can be pushed.
constexpr double kMinRadiusFraction = 0.05;
// Step while particle springs are loaded, as a fraction of their reference step dt_k.
constexpr double kContactStepFraction = 0.5;

// Grid extent for a point cloud; cells of size `cell`, capped in number for pathological spreads.
struct GridShape {
  double r0, z0, cell;
  int nr, nz;
};

GridShape grid_shape(double r0, double r1, double z0, double z1, double cell) {
  GridShape g{r0 - cell, z0 - cell, cell, 0, 0};
  g.nr = std::max(1, static_cast<int>((r1 - g.r0) / cell) + 2);
  g.nz = std::max(1, static_cast<int>((z1 - g.z0) / cell) + 2);
  while (static_cast<long>(g.nr) * g.nz > 4'000'000) {
    g.cell *= 2;
    g.nr = g.nr / 2 + 1;
    g.nz = g.nz / 2 + 1;
  }
  return g;
}

// The spring–dashpot–friction law shared by both kinds of contact. n points from A to B, v_rel is
// v_B - v_A. Returns the force on B (A gets the opposite).
struct PairForce {
  double fr, fz, normal;
};

PairForce contact_law(const ParticleContactParams& p, double overlap, double nr, double nz, double vr_rel,
                      double vz_rel, double m_reduced, double dt, double dt_k) {
  const double k = p.penalty_scale * m_reduced / (dt_k * dt_k);
  const double c = 2.0 * p.damping_ratio * std::sqrt(m_reduced * k);
  const double vn = vr_rel * nr + vz_rel * nz;  // > 0: separating
  const double fn = std::max(0.0, k * overlap - c * vn);
  // Tangential slip and Coulomb friction, never more than what stops the slip in one step.
  const double tr = -nz, tz = nr;
  const double vt = vr_rel * tr + vz_rel * tz;
  const double ft = -std::copysign(std::min(p.friction * fn, m_reduced * std::abs(vt) / dt), vt);
  return {fn * nr + ft * tr, fn * nz + ft * tz, fn};
}

}  // namespace

void ParticleContact::build_particle_grid(const ParticleStore& particles) {
  const int np = particles.size();
  double r0 = 1e300, r1 = -1e300, z0 = 1e300, z1 = -1e300, rmax = 0;
  for (int i = 0; i < np; ++i) {
    r0 = std::min(r0, particles.r[i]);
    r1 = std::max(r1, particles.r[i]);
    z0 = std::min(z0, particles.z[i]);
    z1 = std::max(z1, particles.z[i]);
    rmax = std::max(rmax, particles.nominal_radius[i]);
  }
  // Cells at least a particle diameter wide, and no more cells than twice the particles (a cloud
  // spread over a large region would otherwise cost its empty cells every step).
  const double sparse_cell = std::sqrt((r1 - r0 + 2 * rmax) * (z1 - z0 + 2 * rmax) / (2.0 * np));
  const GridShape g = grid_shape(r0, r1, z0, z1, std::max(2.0 * rmax, sparse_cell));
  p_cell_ = g.cell;
  p_r0_ = g.r0;
  p_z0_ = g.z0;
  p_nr_ = g.nr;
  p_nz_ = g.nz;
  p_start_.assign(static_cast<std::size_t>(p_nr_) * p_nz_ + 1, 0);
  auto cell_of = [&](int i) {
    const int ci = std::clamp(static_cast<int>((particles.r[i] - p_r0_) / p_cell_), 0, p_nr_ - 1);
    const int cj = std::clamp(static_cast<int>((particles.z[i] - p_z0_) / p_cell_), 0, p_nz_ - 1);
    return static_cast<std::size_t>(cj) * p_nr_ + ci;
  };
  for (int i = 0; i < np; ++i) p_start_[cell_of(i) + 1]++;
  for (std::size_t c = 1; c < p_start_.size(); ++c) p_start_[c] += p_start_[c - 1];
  p_items_.resize(np);
  p_slot_.resize(np);
  p_cell_of_.resize(np);
  p_fill_.assign(p_start_.begin(), p_start_.end() - 1);
  for (int i = 0; i < np; ++i) {
    const std::size_t c = cell_of(i);
    p_cell_of_[i] = static_cast<int>(c);
    p_slot_[i] = p_fill_[c];
    p_items_[p_fill_[c]++] = i;
  }
}

int ParticleContact::particle_pairs(ParticleStore& P, double dt) {
  int touching = 0;
  // Each pair once: later particles of the same cell, and particles of four of the eight
  // neighbour cells. The loop runs over particles, not cells, so empty cells cost nothing.
  static const int offsets[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int i = 0; i < P.size(); ++i) {
    const int c = p_cell_of_[i];
    const int ci = c % p_nr_, cj = c / p_nr_;
    for (const auto& off : offsets) {
      const int ni = ci + off[0], nj = cj + off[1];
      if (ni < 0 || nj < 0 || ni >= p_nr_ || nj >= p_nz_) continue;
      const std::size_t nc = static_cast<std::size_t>(nj) * p_nr_ + ni;
      const int first = static_cast<int>(nc) == c ? p_slot_[i] + 1 : p_start_[nc];
      for (int b = first; b < p_start_[nc + 1]; ++b) {
        const int j = p_items_[b];
        const double dr = P.r[j] - P.r[i], dz = P.z[j] - P.z[i];
        const double d2 = dr * dr + dz * dz, reach = P.radius[i] + P.radius[j];
        const double vr = P.vr[j] - P.vr[i], vz = P.vz[j] - P.vz[i];
        // The pair's spring time: the finer particle's (ParticleStore::contact_time_scale).
        const double dt_pair = dt_stiffness_ * std::min(P.contact_time_scale[i], P.contact_time_scale[j]);
        if (d2 >= reach * reach) {
          // Not touching: keep the step small enough that an approaching pair cannot jump in.
          const double d = std::sqrt(d2);
          const double closing = -(vr * dr + vz * dz) / d;
          if (closing > 0 && d - reach < closing * 2.0 * dt)
            dt_limit_ =
                std::min({dt_limit_, kContactStepFraction * dt_pair,
                          params_.closing_fraction * std::min(P.nominal_radius[i], P.nominal_radius[j]) / closing});
          continue;
        }
        const double d = std::sqrt(d2);
        if (d <= 0) continue;
        const double nr = dr / d, nz = dz / d;
        const double closing_now = -(vr * nr + vz * nz);
        double overlap = reach - d;
        const double excess = overlap - earned_overlap(i, closing_now, dt) - earned_overlap(j, closing_now, dt);
        if (excess > 0) {
          // Overlap that no motion produced (a face or particle appeared inside it): the two
          // radii give it up instead of a spring releasing energy nobody stored.
          shrink(P, i, 0.5 * excess);
          shrink(P, j, 0.5 * excess);
          overlap = P.radius[i] + P.radius[j] - d;
          if (overlap <= 0) continue;
        }
        note_overlap(i, overlap);
        note_overlap(j, overlap);
        const double m_red = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
        const PairForce f = contact_law(params_, overlap, nr, nz, vr, vz, m_red, dt, dt_pair);
        loaded_spring_time_ = std::min(loaded_spring_time_, dt_pair);
        P.fr[j] += f.fr;
        P.fz[j] += f.fz;
        P.fr[i] -= f.fr;
        P.fz[i] -= f.fz;
        pair_axial_by_part_[P.part[j]] += f.fz;
        pair_axial_by_part_[P.part[i]] -= f.fz;
        const double closing = -(vr * nr + vz * nz);
        if (closing > 0)
          dt_limit_ = std::min(dt_limit_,
                               params_.closing_fraction * std::min(P.nominal_radius[i], P.nominal_radius[j]) / closing);
        ++touching;
      }
    }
  }
  return touching;
}

void ParticleContact::build_face_grid(const NodeStore& nodes, const PenaltyContact& surfaces) {
  double r0 = 1e300, r1 = -1e300, z0 = 1e300, z1 = -1e300, total = 0;
  int count = 0;
  for (int p = 0; p < surfaces.num_parts(); ++p)
    for (const auto& s : surfaces.surface(p).segments) {
      for (int n : s) {
        r0 = std::min(r0, nodes.r[n]);
        r1 = std::max(r1, nodes.r[n]);
        z0 = std::min(z0, nodes.z[n]);
        z1 = std::max(z1, nodes.z[n]);
      }
      total += std::hypot(nodes.r[s[1]] - nodes.r[s[0]], nodes.z[s[1]] - nodes.z[s[0]]);
      ++count;
    }
  f_nr_ = f_nz_ = 0;
  if (count == 0) return;
  const GridShape g = grid_shape(r0, r1, z0, z1, std::max(2.0 * total / count, p_cell_));
  f_cell_ = g.cell;
  f_r0_ = g.r0;
  f_z0_ = g.z0;
  f_nr_ = g.nr;
  f_nz_ = g.nz;
  f_start_.assign(static_cast<std::size_t>(f_nr_) * f_nz_ + 1, 0);
  // A face is binned in every cell its bounding box, padded by the largest particle radius, meets.
  const double pad = 0.5 * p_cell_;
  auto range = [&](const std::array<int, 2>& s, int& i0, int& i1, int& j0, int& j1) {
    const double ra = nodes.r[s[0]], rb = nodes.r[s[1]], za = nodes.z[s[0]], zb = nodes.z[s[1]];
    i0 = std::clamp(static_cast<int>((std::min(ra, rb) - pad - f_r0_) / f_cell_), 0, f_nr_ - 1);
    i1 = std::clamp(static_cast<int>((std::max(ra, rb) + pad - f_r0_) / f_cell_), 0, f_nr_ - 1);
    j0 = std::clamp(static_cast<int>((std::min(za, zb) - pad - f_z0_) / f_cell_), 0, f_nz_ - 1);
    j1 = std::clamp(static_cast<int>((std::max(za, zb) + pad - f_z0_) / f_cell_), 0, f_nz_ - 1);
  };
  for (int p = 0; p < surfaces.num_parts(); ++p)
    for (const auto& s : surfaces.surface(p).segments) {
      int i0, i1, j0, j1;
      range(s, i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) f_start_[static_cast<std::size_t>(j) * f_nr_ + i + 1]++;
    }
  for (std::size_t c = 1; c < f_start_.size(); ++c) f_start_[c] += f_start_[c - 1];
  f_items_.resize(f_start_.back());
  f_fill_.assign(f_start_.begin(), f_start_.end() - 1);
  for (int p = 0; p < surfaces.num_parts(); ++p) {
    const auto& segs = surfaces.surface(p).segments;
    for (int k = 0; k < static_cast<int>(segs.size()); ++k) {
      int i0, i1, j0, j1;
      range(segs[k], i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) f_items_[f_fill_[static_cast<std::size_t>(j) * f_nr_ + i]++] = {p, k};
    }
  }
}

int ParticleContact::particle_faces(ParticleStore& P, NodeStore& nodes, const PenaltyContact& surfaces, double dt) {
  if (f_nr_ == 0) return 0;
  int touching = 0;
  for (int i = 0; i < P.size(); ++i) {
    const int ci = static_cast<int>((P.r[i] - f_r0_) / f_cell_);
    const int cj = static_cast<int>((P.z[i] - f_z0_) / f_cell_);
    if (ci < 0 || cj < 0 || ci >= f_nr_ || cj >= f_nz_) continue;
    const std::size_t c = static_cast<std::size_t>(cj) * f_nr_ + ci;
    for (int k = f_start_[c]; k < f_start_[c + 1]; ++k) {
      const double a_i = P.radius[i];
      const auto [part, sidx] = f_items_[k];
      const auto& seg = surfaces.surface(part).segments[sidx];
      const int a = seg[0], b = seg[1];
      const double tr = nodes.r[b] - nodes.r[a], tz = nodes.z[b] - nodes.z[a];
      const double len2 = tr * tr + tz * tz;
      const double dr = P.r[i] - nodes.r[a], dz = P.z[i] - nodes.z[a];
      const double xi_raw = (dr * tr + dz * tz) / len2;
      // Each face owns its interior and its start point: a corner node (the end of one face and
      // the start of the next) is then touched once, not twice.
      if (xi_raw > 1.0) continue;
      const double xi = std::max(0.0, xi_raw);
      const double len = std::sqrt(len2);
      const double out_r = tz / len, out_z = -tr / len;
      const double signed_gap = dr * out_r + dz * out_z;  // centre's distance outside the face
      const double na = 1.0 - xi, nb = xi;  // the linear shape functions at the contact point
      double wa = na, wb = nb;  // the nodes' shares of the force (see ParticleContactParams)
      if (params_.mass_weighted_face_load) {
        const double ma = na * nodes.mass[a], mb = nb * nodes.mass[b];
        if (ma + mb > 0) {
          wa = ma / (ma + mb);
          wb = mb / (ma + mb);
        }
      }
      const double vr_face = wa * nodes.vr[a] + wb * nodes.vr[b], vz_face = wa * nodes.vz[a] + wb * nodes.vz[b];
      const double vr = P.vr[i] - vr_face, vz = P.vz[i] - vz_face;
      // The particle's centre must be on the outer side of the face. (Pushing out centres found
      // behind a face was tried: the push released energy nobody stored and runs went unstable.)
      // The exception is a centre that is behind the face by less than its nominal radius and got
      // there by its own motion: it crossed this face during the last step (outside a step ago,
      // x^n = x^{n+1} - dt v^{n+1/2}, relative to the face) or it was already pressing on this
      // same face the step before. Its overlap was earned by the approach, so the spring stores
      // no more than the approach brought. Without this a fast particle whose spring (fixed at
      // dt_first) cannot stop it within its radius tunnels through the wall: debris was seen
      // behind an intact 6 mm rear wall.
      const long long face_key = (static_cast<long long>(part) << 32) | sidx;
      bool crossed = false;
      if (signed_gap <= 0.0) {
        if (xi_raw < 0.0 || -signed_gap >= P.nominal_radius[i]) continue;
        const double gap_before = signed_gap - previous_dt_ * (vr * out_r + vz * out_z);
        if (!(gap_before > 0.0 || last_face_[i] == face_key)) continue;
        crossed = true;
      }
      double nr, nz, d;
      if (xi_raw >= 0.0 || crossed) {
        nr = out_r;
        nz = out_z;
        d = signed_gap;  // face interior: along the normal
      } else {
        const double pr = dr, pz = dz;  // from the start point to the centre
        d = std::sqrt(pr * pr + pz * pz);
        if (d <= 0) continue;
        nr = pr / d;
        nz = pz / d;
      }
      const double dt_spring = dt_stiffness_ * P.contact_time_scale[i];
      if (d >= a_i) {
        const double closing = -(vr * nr + vz * nz);
        if (closing > 0 && d - a_i < closing * 2.0 * dt)
          dt_limit_ = std::min(
              {dt_limit_, kContactStepFraction * dt_spring, params_.closing_fraction * P.nominal_radius[i] / closing});
        continue;
      }
      const double m_face = na * nodes.mass[a] + nb * nodes.mass[b];
      if (m_face <= 0) continue;
      double overlap = P.radius[i] - d;
      const double excess = overlap - earned_overlap(i, -(vr * nr + vz * nz), dt);
      if (excess > 0) {
        shrink(P, i, excess);  // unearned overlap (see particle_pairs)
        overlap = P.radius[i] - d;
        if (overlap <= 0) continue;
      }
      note_overlap(i, overlap);
      this_face_[i] = face_key;
      const double m_red = P.mass[i] * m_face / (P.mass[i] + m_face);
      const PairForce f = contact_law(params_, overlap, nr, nz, vr, vz, m_red, dt, dt_spring);
      loaded_spring_time_ = std::min(loaded_spring_time_, dt_spring);
      P.fr[i] += f.fr;
      P.fz[i] += f.fz;
      nodes.fr[a] -= wa * f.fr;
      nodes.fz[a] -= wa * f.fz;
      nodes.fr[b] -= wb * f.fr;
      nodes.fz[b] -= wb * f.fz;
      nodes.fr_contact[a] -= wa * f.fr;
      nodes.fz_contact[a] -= wa * f.fz;
      nodes.fr_contact[b] -= wb * f.fr;
      nodes.fz_contact[b] -= wb * f.fz;
      face_axial_by_part_[P.part[i]] += f.fz;
      face_axial_by_part_[part] -= f.fz;
      const double closing = -(vr * nr + vz * nz);
      if (closing > 0) dt_limit_ = std::min(dt_limit_, params_.closing_fraction * P.nominal_radius[i] / closing);
      ++touching;
    }
  }
  return touching;
}

double ParticleContact::face_clearance(const ParticleStore& P, int i, const NodeStore& nodes,
                                       const PenaltyContact& surfaces) const {
  double clearance = P.nominal_radius[i];
  if (f_nr_ == 0) return clearance;
  const int ci = static_cast<int>((P.r[i] - f_r0_) / f_cell_);
  const int cj = static_cast<int>((P.z[i] - f_z0_) / f_cell_);
  if (ci < 0 || cj < 0 || ci >= f_nr_ || cj >= f_nz_) return clearance;
  const std::size_t c = static_cast<std::size_t>(cj) * f_nr_ + ci;
  for (int k = f_start_[c]; k < f_start_[c + 1]; ++k) {
    const auto [part, sidx] = f_items_[k];
    const auto& seg = surfaces.surface(part).segments[sidx];
    const int a = seg[0], b = seg[1];
    const double tr = nodes.r[b] - nodes.r[a], tz = nodes.z[b] - nodes.z[a];
    const double len2 = tr * tr + tz * tz;
    const double dr = P.r[i] - nodes.r[a], dz = P.z[i] - nodes.z[a];
    const double xi = std::clamp((dr * tr + dz * tz) / len2, 0.0, 1.0);
    const double pr = dr - xi * tr, pz = dz - xi * tz;
    clearance = std::min(clearance, std::sqrt(pr * pr + pz * pz));
  }
  return clearance;
}

void ParticleContact::fit_radii(ParticleStore& P, const NodeStore& nodes, const PenaltyContact& surfaces) {
  may_shrink_.assign(P.size(), 0);
  for (const auto& [r, z, reach] : new_faces_) {
    const double extent = reach + p_cell_;
    const int i0 = std::clamp(static_cast<int>((r - extent - p_r0_) / p_cell_), 0, p_nr_ - 1);
    const int i1 = std::clamp(static_cast<int>((r + extent - p_r0_) / p_cell_), 0, p_nr_ - 1);
    const int j0 = std::clamp(static_cast<int>((z - extent - p_z0_) / p_cell_), 0, p_nz_ - 1);
    const int j1 = std::clamp(static_cast<int>((z + extent - p_z0_) / p_cell_), 0, p_nz_ - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * p_nr_ + i;
        for (int b = p_start_[c]; b < p_start_[c + 1]; ++b) may_shrink_[p_items_[b]] = 1;
      }
  }
  new_faces_.clear();
  for (int i = 0; i < P.size(); ++i) {
    // SPH debris (no particle–particle contact: its particles meet through their own pair
    // forces) sets the nominal radius to half the particle's current spacing each step
    // (SphCoupling), so a compressed particle's radius follows it down.
    if (!params_.particle_pairs) P.radius[i] = std::min(P.radius[i], P.nominal_radius[i]);
    if (P.radius[i] >= P.nominal_radius[i] && !may_shrink_[i]) continue;
    double clearance = face_clearance(P, i, nodes, surfaces);
    const int ci = std::clamp(static_cast<int>((P.r[i] - p_r0_) / p_cell_), 0, p_nr_ - 1);
    const int cj = std::clamp(static_cast<int>((P.z[i] - p_z0_) / p_cell_), 0, p_nz_ - 1);
    if (params_.particle_pairs)  // else (SPH) neighbours leave the contact radius alone: faces fit it
      for (int nj = std::max(0, cj - 1); nj <= std::min(p_nz_ - 1, cj + 1); ++nj)
        for (int ni = std::max(0, ci - 1); ni <= std::min(p_nr_ - 1, ci + 1); ++ni) {
          const std::size_t nc = static_cast<std::size_t>(nj) * p_nr_ + ni;
          for (int b = p_start_[nc]; b < p_start_[nc + 1]; ++b) {
            const int j = p_items_[b];
            if (j == i) continue;
            const double d = std::hypot(P.r[j] - P.r[i], P.z[j] - P.z[i]);
            // a neighbour still being fitted gets half the gap
            const double other = P.radius[j] > 0.0 ? P.radius[j] : 0.5 * d;
            clearance = std::min(clearance, d - other);
          }
        }
    // Grow only into free space; a newborn particle starts at the space it has, and one beside a
    // face just exposed shrinks to the space it has now.
    const double grown = may_shrink_[i] ? std::max(clearance, 0.0) : std::max(P.radius[i], std::max(clearance, 0.0));
    P.radius[i] = std::min(P.nominal_radius[i], grown);
    if (P.radius[i] <= 0.0) P.radius[i] = kMinRadiusFraction * P.nominal_radius[i];
  }
}

int ParticleContact::apply(ParticleStore& particles, NodeStore& nodes, const PenaltyContact& surfaces, double dt,
                           double dt_stiffness) {
  dt_stiffness_ = dt_stiffness;
  previous_dt_ = current_dt_ > 0 ? current_dt_ : dt;
  current_dt_ = dt;
  dt_limit_ = std::numeric_limits<double>::max();
  loaded_spring_time_ = dt_stiffness;
  face_axial_by_part_.assign(surfaces.num_parts(), 0.0);
  pair_axial_by_part_.assign(surfaces.num_parts(), 0.0);
  if (particles.size() == 0) {
    new_faces_.clear();
    return 0;
  }
  build_particle_grid(particles);
  build_face_grid(nodes, surfaces);
  // Surfaces rebuilt since the last step (faces exposed by conversion) renumber the segments:
  // a remembered face would then name another one.
  const bool faces_renumbered = !new_faces_.empty();
  fit_radii(particles, nodes, surfaces);
  last_overlap_.swap(this_overlap_);
  last_overlap_.resize(particles.size(), 0.0);  // newborn particles have earned nothing yet
  this_overlap_.assign(particles.size(), 0.0);
  last_face_.swap(this_face_);
  last_face_.resize(particles.size(), -1);
  if (faces_renumbered) last_face_.assign(particles.size(), -1);
  this_face_.assign(particles.size(), -1);
  const int touching =
      (params_.particle_pairs ? particle_pairs(particles, dt) : 0) + particle_faces(particles, nodes, surfaces, dt);
  // While springs are loaded or about to be, resolve each contact in about ten steps or more (the
  // contact lasts pi / omega = pi dt_k / sqrt(s); at s = 0.4 that is ~5 dt_k, so dt <= dt_k / 2),
  // dt_k being the stiffest loaded spring's time.
  if (touching > 0) dt_limit_ = std::min(dt_limit_, kContactStepFraction * loaded_spring_time_);
  return touching;
}

}  // namespace hvi
