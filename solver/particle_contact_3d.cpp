#include "particle_contact_3d.hpp"

#include <algorithm>
#include <cmath>

namespace hvi {

namespace {
std::int64_t corner_key(const std::array<int, 4>& f) {
  return (static_cast<std::int64_t>(f[0]) << 32) | static_cast<std::uint32_t>(f[2]);
}
}  // namespace

void ParticleContact3::contact_force(double fn, const double n[3], const double u[3], double closing, double m_reduced,
                                     double dt, double f[3]) const {
  double t[3], slip = 0;
  for (int k = 0; k < 3; ++k) {
    t[k] = u[k] + closing * n[k];  // u - (u . n) n, with closing = -u . n
    slip += t[k] * t[k];
  }
  slip = std::sqrt(slip);
  const double ft = slip > 0 ? std::min(params_.friction * fn, m_reduced * slip / dt) / slip : 0.0;
  for (int k = 0; k < 3; ++k) f[k] = fn * n[k] - ft * t[k];
}

void ParticleContact3::build_particle_grid(const ParticleStore3& P, double r_max, const double lo[3],
                                           const double hi[3]) {
  // a cell holds every neighbour within reach: two radii and as much again for the step limit
  p_cell_ = 4.0 * r_max;
  long cells = 1;
  for (int k = 0; k < 3; ++k) {
    p_lo_[k] = lo[k];
    p_n_[k] = std::max(1, static_cast<int>((hi[k] - lo[k]) / p_cell_) + 1);
    cells *= p_n_[k];
  }
  while (cells > 8'000'000) {  // a few far strays: coarser cells, never unbounded memory
    p_cell_ *= 2;
    cells = 1;
    for (int k = 0; k < 3; ++k) cells *= (p_n_[k] = p_n_[k] / 2 + 1);
  }
  p_start_.assign(static_cast<std::size_t>(cells) + 1, 0);
  std::vector<std::size_t> cell_of(P.size());
  for (int i = 0; i < P.size(); ++i) {
    const double x[3] = {P.x[i], P.y[i], P.z[i]};
    std::size_t c = 0, stride = 1;
    for (int k = 0; k < 3; ++k) {
      c += stride * std::min(p_n_[k] - 1, static_cast<int>((x[k] - p_lo_[k]) / p_cell_));
      stride *= p_n_[k];
    }
    cell_of[i] = c;
    p_start_[c + 1]++;
  }
  for (std::size_t c = 1; c < p_start_.size(); ++c) p_start_[c] += p_start_[c - 1];
  p_items_.resize(P.size());
  std::vector<int> fill(p_start_.begin(), p_start_.end() - 1);
  for (int i = 0; i < P.size(); ++i) p_items_[fill[cell_of[i]]++] = i;
}

int ParticleContact3::particle_pairs(ParticleStore3& P, double dt) {
  const int np = P.size();
  pair_forces_.resize(np);
  int touching = 0;
  double limit = dt_limit_;
  // Find (parallel): particle i's touching neighbours j > i and their forces, from the state alone.
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads_) if (threads_ > 1) reduction(+ : touching) \
    reduction(min : limit)
  for (int i = 0; i < np; ++i) {
    std::vector<PairForce>& found = pair_forces_[i];
    found.clear();
    const double xi[3] = {P.x[i], P.y[i], P.z[i]};
    int ci[3];
    for (int k = 0; k < 3; ++k) ci[k] = std::min(p_n_[k] - 1, static_cast<int>((xi[k] - p_lo_[k]) / p_cell_));
    for (int a = std::max(0, ci[0] - 1); a <= std::min(p_n_[0] - 1, ci[0] + 1); ++a)
      for (int b = std::max(0, ci[1] - 1); b <= std::min(p_n_[1] - 1, ci[1] + 1); ++b)
        for (int c = std::max(0, ci[2] - 1); c <= std::min(p_n_[2] - 1, ci[2] + 1); ++c) {
          const std::size_t cell = a + static_cast<std::size_t>(p_n_[0]) * (b + static_cast<std::size_t>(p_n_[1]) * c);
          for (int q = p_start_[cell]; q < p_start_[cell + 1]; ++q) {
            const int j = p_items_[q];
            if (j <= i) continue;
            const double d[3] = {P.x[i] - P.x[j], P.y[i] - P.y[j], P.z[i] - P.z[j]};
            const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            const double reach = P.radius[i] + P.radius[j];
            if (!(dist > 0.0) || dist > 2.0 * reach) continue;
            const double n[3] = {d[0] / dist, d[1] / dist, d[2] / dist};  // from j to i
            const double u[3] = {P.vx[i] - P.vx[j], P.vy[i] - P.vy[j], P.vz[i] - P.vz[j]};
            const double closing = -(u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
            if (closing > 0)
              limit = std::min(limit, params_.closing_fraction * std::min(P.radius[i], P.radius[j]) / closing);
            const double overlap = reach - dist;
            if (overlap <= 0.0) continue;
            PairForce hit{j, (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j), Spring{}, {}};
            const auto prev = pairs_prev_.find(hit.key);
            const double m_reduced = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
            const double fn = spring_force(prev == pairs_prev_.end() ? nullptr : &prev->second, hit.now, overlap,
                                           closing, m_reduced, dt);
            contact_force(fn, n, u, closing, m_reduced, dt, hit.f);
            found.push_back(hit);
            ++touching;
          }
        }
  }
  dt_limit_ = limit;
  // Add (ordered): in particle order, each i's pairs in the order found.
  for (int i = 0; i < np; ++i)
    for (const PairForce& h : pair_forces_[i]) {
      pair_z_by_part_[P.part[i]] += h.f[2];
      pair_z_by_part_[P.part[h.j]] -= h.f[2];
      P.fx[i] += h.f[0];
      P.fy[i] += h.f[1];
      P.fz[i] += h.f[2];
      P.fx[h.j] -= h.f[0];
      P.fy[h.j] -= h.f[1];
      P.fz[h.j] -= h.f[2];
      pairs_now_[h.key] = h.now;
    }
  return touching;
}

void ParticleContact3::build_face_grid(const NodeStore3& nodes, const PenaltyContact3& surfaces, double pad,
                                       const double particles_lo[3], const double particles_hi[3]) {
  f_items_.clear();
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  double total = 0;
  int count = 0;
  f_sphere_.resize(surfaces.num_parts());
  // Only the faces within `pad` of the particles' box can touch one (a sphere reaches at most its
  // diameter past a face's box: particle_faces' gap test), so only they are binned; the others are
  // marked with a negative radius. Early in a run the debris is a small cloud over large plates.
  const auto far_from_particles = [&](const std::array<int, 4>& face) {
    for (int k = 0; k < 3; ++k) {
      const std::vector<double>& c = k == 0 ? nodes.x : k == 1 ? nodes.y : nodes.z;
      const double a = std::min({c[face[0]], c[face[1]], c[face[2]], c[face[3]]});
      const double b = std::max({c[face[0]], c[face[1]], c[face[2]], c[face[3]]});
      if (a > particles_hi[k] + pad || b < particles_lo[k] - pad) return true;
    }
    return false;
  };
  // Each face's bounding sphere and diagonal in parallel, each into its own slot; the grid's box
  // (min and max: exact in any order) reduced across threads, the diagonals summed in face order
  // after the loop, so the cell size is the same to the bit for every thread count.
  for (int part = 0; part < surfaces.num_parts(); ++part) {
    const auto& faces = surfaces.surface(part).faces;
    const int nf = static_cast<int>(faces.size());
    std::vector<std::array<double, 4>>& spheres = f_sphere_[part];
    spheres.assign(faces.size(), {0, 0, 0, -1});
    f_diagonal_.assign(faces.size(), -1.0);
    double lo0 = lo[0], lo1 = lo[1], lo2 = lo[2], hi0 = hi[0], hi1 = hi[1], hi2 = hi[2];
    // clang-format off
#pragma omp parallel for schedule(static) num_threads(threads_) if (threads_ > 1) \
    reduction(min : lo0, lo1, lo2) reduction(max : hi0, hi1, hi2)
    // clang-format on
    for (int f = 0; f < nf; ++f) {
      const auto& face = faces[f];
      if (far_from_particles(face)) continue;  // stays marked with radius -1
      std::array<double, 4> sphere{0, 0, 0, 0};
      for (int n : face) {
        sphere[0] += 0.25 * nodes.x[n];
        sphere[1] += 0.25 * nodes.y[n];
        sphere[2] += 0.25 * nodes.z[n];
      }
      for (int n : face)
        sphere[3] =
            std::max(sphere[3], std::hypot(nodes.x[n] - sphere[0], nodes.y[n] - sphere[1], nodes.z[n] - sphere[2]));
      spheres[f] = sphere;
      for (int n : face) {
        lo0 = std::min(lo0, nodes.x[n]);
        lo1 = std::min(lo1, nodes.y[n]);
        lo2 = std::min(lo2, nodes.z[n]);
        hi0 = std::max(hi0, nodes.x[n]);
        hi1 = std::max(hi1, nodes.y[n]);
        hi2 = std::max(hi2, nodes.z[n]);
      }
      f_diagonal_[f] = std::hypot(nodes.x[face[2]] - nodes.x[face[0]], nodes.y[face[2]] - nodes.y[face[0]],
                                  nodes.z[face[2]] - nodes.z[face[0]]);
    }
    lo[0] = lo0, lo[1] = lo1, lo[2] = lo2, hi[0] = hi0, hi[1] = hi1, hi[2] = hi2;
    for (int f = 0; f < nf; ++f)
      if (f_diagonal_[f] >= 0) {
        total += f_diagonal_[f];
        ++count;
      }
  }
  f_start_.assign(1, 0);
  if (count == 0) return;
  f_cell_ = std::max(2.0 * total / count, 2.0 * pad);
  long cells = 1;
  for (int k = 0; k < 3; ++k) {
    f_lo_[k] = lo[k] - pad;
    f_n_[k] = std::max(1, static_cast<int>((hi[k] + pad - f_lo_[k]) / f_cell_) + 1);
    cells *= f_n_[k];
  }
  while (cells > 8'000'000) {
    f_cell_ *= 2;
    cells = 1;
    for (int k = 0; k < 3; ++k) cells *= (f_n_[k] = f_n_[k] / 2 + 1);
  }
  auto range = [&](const std::array<int, 4>& face, int c0[3], int c1[3]) {
    for (int k = 0; k < 3; ++k) {
      double a = 1e300, b = -1e300;
      for (int n : face) {
        const double x = k == 0 ? nodes.x[n] : k == 1 ? nodes.y[n] : nodes.z[n];
        a = std::min(a, x);
        b = std::max(b, x);
      }
      c0[k] = std::clamp(static_cast<int>((a - pad - f_lo_[k]) / f_cell_), 0, f_n_[k] - 1);
      c1[k] = std::clamp(static_cast<int>((b + pad - f_lo_[k]) / f_cell_), 0, f_n_[k] - 1);
    }
  };
  auto index = [&](int a, int b, int c) {
    return a + static_cast<std::size_t>(f_n_[0]) * (b + static_cast<std::size_t>(f_n_[1]) * c);
  };
  f_start_.assign(static_cast<std::size_t>(cells) + 1, 0);
  int c0[3], c1[3];
  for (int part = 0; part < surfaces.num_parts(); ++part)
    for (std::size_t f = 0; f < surfaces.surface(part).faces.size(); ++f) {
      if (f_sphere_[part][f][3] < 0) continue;
      range(surfaces.surface(part).faces[f], c0, c1);
      for (int c = c0[2]; c <= c1[2]; ++c)
        for (int b = c0[1]; b <= c1[1]; ++b)
          for (int a = c0[0]; a <= c1[0]; ++a) f_start_[index(a, b, c) + 1]++;
    }
  for (std::size_t c = 1; c < f_start_.size(); ++c) f_start_[c] += f_start_[c - 1];
  f_items_.resize(f_start_.back());
  std::vector<int> fill(f_start_.begin(), f_start_.end() - 1);
  for (int part = 0; part < surfaces.num_parts(); ++part) {
    const auto& faces = surfaces.surface(part).faces;
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
      if (f_sphere_[part][f][3] < 0) continue;
      range(faces[f], c0, c1);
      for (int c = c0[2]; c <= c1[2]; ++c)
        for (int b = c0[1]; b <= c1[1]; ++b)
          for (int a = c0[0]; a <= c1[0]; ++a) f_items_[fill[index(a, b, c)]++] = {part, f};
    }
  }
}

int ParticleContact3::particle_faces(ParticleStore3& P, NodeStore3& nodes, const PenaltyContact3& surfaces, double dt) {
  if (f_start_.size() < 2) return 0;
  const int np = P.size();
  face_forces_.assign(np, FaceForce{});
  int touching = 0;
  double limit = dt_limit_;
  // Find (parallel): each particle's face and force, and its own force and spring; the nodes' shares
  // are added below, in particle order.
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads_) if (threads_ > 1) reduction(+ : touching) \
    reduction(min : limit)
  for (int i = 0; i < np; ++i) {
    const double p[3] = {P.x[i], P.y[i], P.z[i]};
    int ci[3];
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      ci[k] = static_cast<int>((p[k] - f_lo_[k]) / f_cell_);
      outside = outside || p[k] < f_lo_[k] || ci[k] >= f_n_[k];
    }
    if (outside) continue;
    const std::size_t cell =
        ci[0] + static_cast<std::size_t>(f_n_[0]) * (ci[1] + static_cast<std::size_t>(f_n_[1]) * ci[2]);
    const double r = P.radius[i];
    // Of the faces whose plane the sphere reaches (its centre outside, or behind by less than its
    // radius), the one it pressed on last step while still among them, else the shallowest.
    int best_part = -1, best_face = -1;
    bool kept = false;
    FaceHit hit;
    for (int q = f_start_[cell]; q < f_start_[cell + 1]; ++q) {
      const auto [part, f] = f_items_[q];
      const auto& sphere = f_sphere_[part][f];
      const double reach = sphere[3] + 2.0 * r;
      const double dx = p[0] - sphere[0], dy = p[1] - sphere[1], dz = p[2] - sphere[2];
      if (dx * dx + dy * dy + dz * dz > reach * reach) continue;
      const auto& face = surfaces.surface(part).faces[f];
      const FaceHit h = locate_on_face(nodes, face, p);
      if (!h.inside || h.gap <= -r || h.gap >= 2.0 * r) continue;
      double vf[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        vf[0] += h.w[k] * nodes.vx[face[k]];
        vf[1] += h.w[k] * nodes.vy[face[k]];
        vf[2] += h.w[k] * nodes.vz[face[k]];
      }
      const double closing =
          -((P.vx[i] - vf[0]) * h.normal[0] + (P.vy[i] - vf[1]) * h.normal[1] + (P.vz[i] - vf[2]) * h.normal[2]);
      if (closing > 0) limit = std::min(limit, params_.closing_fraction * r / closing);
      if (h.gap >= r || kept) continue;
      const bool is_previous = face_key_prev_[i] == corner_key(face);
      if (!is_previous && best_face >= 0 && h.gap <= hit.gap) continue;
      kept = is_previous;
      best_part = part;
      best_face = f;
      hit = h;
    }
    if (best_face < 0) continue;
    const auto& face = surfaces.surface(best_part).faces[best_face];
    double m_face = 0, vf[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      m_face += hit.w[k] * nodes.mass[face[k]];
      vf[0] += hit.w[k] * nodes.vx[face[k]];
      vf[1] += hit.w[k] * nodes.vy[face[k]];
      vf[2] += hit.w[k] * nodes.vz[face[k]];
    }
    if (!(m_face > 0.0)) continue;
    const double u[3] = {P.vx[i] - vf[0], P.vy[i] - vf[1], P.vz[i] - vf[2]};
    const double* n = hit.normal;
    const double closing = -(u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
    const double m_reduced = P.mass[i] * m_face / (P.mass[i] + m_face);
    const std::int64_t key = corner_key(face);
    const bool same = face_key_prev_[i] == key;
    face_key_now_[i] = key;
    const double fn = spring_force(same ? &face_prev_[i] : nullptr, face_now_[i], r - hit.gap, closing, m_reduced, dt);
    double f[3];
    contact_force(fn, n, u, closing, m_reduced, dt, f);
    P.fx[i] += f[0];
    P.fy[i] += f[1];
    P.fz[i] += f[2];
    FaceForce& out = face_forces_[i];
    out.part = best_part;
    out.face = best_face;
    for (int k = 0; k < 4; ++k) out.w[k] = hit.w[k];
    for (int k = 0; k < 3; ++k) out.f[k] = f[k];
    ++touching;
  }
  dt_limit_ = limit;
  // Add (ordered): the faces' nodes take their shares in particle order.
  for (int i = 0; i < np; ++i) {
    const FaceForce& h = face_forces_[i];
    if (h.part < 0) continue;
    const auto& face = surfaces.surface(h.part).faces[h.face];
    face_z_by_part_[P.part[i]] += h.f[2];
    face_z_by_part_[h.part] -= h.f[2];
    for (int k = 0; k < 4; ++k) {
      const int m = face[k];
      nodes.fx[m] -= h.w[k] * h.f[0];
      nodes.fy[m] -= h.w[k] * h.f[1];
      nodes.fz[m] -= h.w[k] * h.f[2];
      nodes.fx_contact[m] -= h.w[k] * h.f[0];
      nodes.fy_contact[m] -= h.w[k] * h.f[1];
      nodes.fz_contact[m] -= h.w[k] * h.f[2];
    }
  }
  return touching;
}

int ParticleContact3::apply(ParticleStore3& P, NodeStore3& nodes, const PenaltyContact3& surfaces, double dt,
                            double dt_stiffness) {
  dt_limit_ = std::numeric_limits<double>::max();
  face_z_by_part_.assign(surfaces.num_parts(), 0.0);
  pair_z_by_part_.assign(surfaces.num_parts(), 0.0);
  if (P.size() == 0) return 0;  // no particle machinery before anything fails
  k_over_m_ = params_.penalty_scale / (dt_stiffness * dt_stiffness);
  pairs_prev_.swap(pairs_now_);
  pairs_now_.clear();
  face_key_prev_.swap(face_key_now_);
  face_prev_.swap(face_now_);
  face_key_prev_.resize(P.size(), -1);
  face_prev_.resize(P.size());
  face_key_now_.assign(P.size(), -1);
  face_now_.assign(P.size(), Spring{});
  // The particles' box and largest radius: both grids' extent and reach.
  double r_max = 0, lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < P.size(); ++i) {
    r_max = std::max(r_max, P.radius[i]);
    const double x[3] = {P.x[i], P.y[i], P.z[i]};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  int touching = 0;
  if (params_.particle_pairs) {
    build_particle_grid(P, r_max, lo, hi);
    touching += particle_pairs(P, dt);
  }
  build_face_grid(nodes, surfaces, 2.0 * r_max, lo, hi);
  touching += particle_faces(P, nodes, surfaces, dt);
  return touching;
}

}  // namespace hvi
