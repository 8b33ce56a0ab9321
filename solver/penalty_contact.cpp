#include "penalty_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "penalty_spring.hpp"

namespace hvi {

namespace {
constexpr double kEndTolerance = 0.02;  // fraction of a segment length

// The size of the element behind face a -> b that a node closing on the face may cross a fraction
// of per step: its smaller extent, the face length or its depth across the face, area / length
// (a, b, c, d counter-clockwise; area by the diagonals' cross product). The face length alone is
// not it: for the 0.25 x 0.125 mm elements under a flyer plate's face the length is twice the
// depth the node actually closes through, and a median of face lengths over a part then depends
// on how many of its faces lie along r and how many along z, i.e. on the block's width.
double face_extent(const NodeStore& nodes, int a, int b, int c, int d) {
  const double length = std::hypot(nodes.r[b] - nodes.r[a], nodes.z[b] - nodes.z[a]);
  const double area = 0.5 * ((nodes.r[c] - nodes.r[a]) * (nodes.z[d] - nodes.z[b]) -
                             (nodes.r[d] - nodes.r[b]) * (nodes.z[c] - nodes.z[a]));
  return length > 0 ? std::min(length, std::abs(area) / length) : 0.0;
}

// A face's key by its two node ids, a << 32 | b (PenaltyContact::face_), and whether a keyed face
// shares a node with face a -> b.
std::int64_t face_key(int a, int b) { return (static_cast<std::int64_t>(a) << 32) | static_cast<std::uint32_t>(b); }
bool shares_a_node(std::int64_t key, int a, int b) {
  const int ka = static_cast<int>(key >> 32), kb = static_cast<int>(key & 0xffffffff);
  return ka == a || ka == b || kb == a || kb == b;
}
}  // namespace

PenaltyContact::PenaltyContact(const NodeStore& nodes, const ElementStore& elems, int num_parts, double penalty_scale,
                               double damping_ratio, double closing_fraction, double carry_angle_deg)
    : surfaces_(num_parts),
      penalty_scale_(penalty_scale),
      damping_ratio_(damping_ratio),
      closing_fraction_(closing_fraction),
      carry_cos_(carry_angle_deg > 0.0 ? std::cos(carry_angle_deg * std::numbers::pi / 180.0) : 2.0) {
  // Neighbour across each element edge (or -1), found once: the surfaces are then rebuilt from it
  // in linear time whenever elements convert.
  std::map<std::pair<int, int>, std::pair<int, int>> first_owner;  // edge -> (element, local edge)
  edge_neighbor_.assign(elems.size(), {-1, -1, -1, -1});
  for (int e = 0; e < elems.size(); ++e) {
    for (int i = 0; i < 4; ++i) {
      const auto key = std::minmax(elems.nodes[e][i], elems.nodes[e][(i + 1) & 3]);
      auto [it, inserted] = first_owner.try_emplace({key.first, key.second}, e, i);
      if (!inserted) {
        edge_neighbor_[e][i] = it->second.first;
        edge_neighbor_[it->second.first][it->second.second] = e;
      }
    }
  }
  rebuild_surfaces(nodes, elems);
}

void PenaltyContact::rebuild_surfaces(const NodeStore& nodes, const ElementStore& elems) {
  // A surface edge is an edge of a live element with no live element across it (eroding contact:
  // faces exposed by conversion join the surface). The element's counter-clockwise orientation is
  // kept, so the outward normal is to the right of a -> b. Edges on the symmetry axis are not
  // contact faces.
  for (auto& s : surfaces_) {
    s.segments.clear();
    s.behind.clear();
    s.nodes.clear();
  }
  on_surface_.assign(nodes.size(), 0);
  for (int e = 0; e < elems.size(); ++e) {
    if (!elems.alive[e]) continue;
    for (int i = 0; i < 4; ++i) {
      const int nb = edge_neighbor_[e][i];
      if (nb >= 0 && elems.alive[nb]) continue;
      const int a = elems.nodes[e][i], b = elems.nodes[e][(i + 1) & 3];
      if (nodes.r[a] == 0.0 && nodes.r[b] == 0.0) continue;
      surfaces_[elems.part[e]].segments.push_back({a, b});
      surfaces_[elems.part[e]].behind.push_back({elems.nodes[e][(i + 2) & 3], elems.nodes[e][(i + 3) & 3]});
      on_surface_[a] = on_surface_[b] = 1;
    }
  }
  for (int n = 0; n < nodes.size(); ++n)
    if (on_surface_[n]) surfaces_[nodes.part[n]].nodes.push_back(n);
  median_extent_.assign(surfaces_.size(), 0.0);
  for (std::size_t p = 0; p < surfaces_.size(); ++p) {
    const ContactSurface& surface = surfaces_[p];
    std::vector<double> extents;
    for (std::size_t s = 0; s < surface.segments.size(); ++s)
      extents.push_back(face_extent(nodes, surface.segments[s][0], surface.segments[s][1], surface.behind[s][0],
                                    surface.behind[s][1]));
    if (extents.empty()) continue;
    std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
    median_extent_[p] = extents[extents.size() / 2];
  }
}

PenaltyContact::Box PenaltyContact::bounding_box(const NodeStore& nodes, int part, double pad) const {
  Box b{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
        -std::numeric_limits<double>::max()};
  for (int n : surfaces_[part].nodes) {
    b.r0 = std::min(b.r0, nodes.r[n]);
    b.r1 = std::max(b.r1, nodes.r[n]);
    b.z0 = std::min(b.z0, nodes.z[n]);
    b.z1 = std::max(b.z1, nodes.z[n]);
  }
  b.r0 -= pad;
  b.r1 += pad;
  b.z0 -= pad;
  b.z1 += pad;
  return b;
}

void PenaltyContact::build_grid(const NodeStore& nodes, int part) {
  const auto& segs = surfaces_[part].segments;
  const auto& behind = surfaces_[part].behind;
  segment_depth_.resize(segs.size());
  segment_extent_.resize(segs.size());
  double total = 0;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const int a = segs[s][0], b = segs[s][1];
    const double len = std::hypot(nodes.r[b] - nodes.r[a], nodes.z[b] - nodes.z[a]);
    // A node deeper than half a segment length is more likely behind another face of the part.
    segment_depth_[s] = 0.5 * len;
    segment_extent_[s] = face_extent(nodes, a, b, behind[s][0], behind[s][1]);
    total += len;
  }
  cell_ = 2.0 * total / std::max<std::size_t>(segs.size(), 1);
  const Box box = bounding_box(nodes, part, cell_);
  grid_r0_ = box.r0;
  grid_z0_ = box.z0;
  grid_nr_ = std::max(1, static_cast<int>((box.r1 - box.r0) / cell_) + 1);
  grid_nz_ = std::max(1, static_cast<int>((box.z1 - box.z0) / cell_) + 1);
  // Very elongated surfaces stay bounded in memory: cap the cell count.
  while (static_cast<long>(grid_nr_) * grid_nz_ > 4'000'000) {
    cell_ *= 2;
    grid_nr_ = grid_nr_ / 2 + 1;
    grid_nz_ = grid_nz_ / 2 + 1;
  }
  cell_start_.assign(static_cast<std::size_t>(grid_nr_) * grid_nz_ + 1, 0);
  auto cell_range = [&](std::size_t s, int& i0, int& i1, int& j0, int& j1) {
    const int a = segs[s][0], b = segs[s][1];
    const double pad = segment_depth_[s];
    i0 = std::clamp(static_cast<int>((std::min(nodes.r[a], nodes.r[b]) - pad - grid_r0_) / cell_), 0, grid_nr_ - 1);
    i1 = std::clamp(static_cast<int>((std::max(nodes.r[a], nodes.r[b]) + pad - grid_r0_) / cell_), 0, grid_nr_ - 1);
    j0 = std::clamp(static_cast<int>((std::min(nodes.z[a], nodes.z[b]) - pad - grid_z0_) / cell_), 0, grid_nz_ - 1);
    j1 = std::clamp(static_cast<int>((std::max(nodes.z[a], nodes.z[b]) + pad - grid_z0_) / cell_), 0, grid_nz_ - 1);
  };
  for (std::size_t s = 0; s < segs.size(); ++s) {
    int i0, i1, j0, j1;
    cell_range(s, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) cell_start_[static_cast<std::size_t>(j) * grid_nr_ + i + 1]++;
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(cell_start_.back());
  std::vector<int>& fill = scratch_fill_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t s = 0; s < segs.size(); ++s) {
    int i0, i1, j0, j1;
    cell_range(s, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        cell_items_[fill[static_cast<std::size_t>(j) * grid_nr_ + i]++] = static_cast<int>(s);
  }
}

int PenaltyContact::contact_pair(NodeStore& nodes, int slave_part, int master_part, double dt) {
  const auto& segs = surfaces_[master_part].segments;
  int active = 0;
  for (int n : surfaces_[slave_part].nodes) {
    const double xr = nodes.r[n], xz = nodes.z[n];
    const int i = static_cast<int>((xr - grid_r0_) / cell_);
    const int j = static_cast<int>((xz - grid_z0_) / cell_);
    if (i < 0 || j < 0 || i >= grid_nr_ || j >= grid_nz_) continue;
    const std::size_t c = static_cast<std::size_t>(j) * grid_nr_ + i;
    // Candidate faces are those the node projects onto (within a small end tolerance, so corner
    // nodes belong to both faces of a corner); of the faces it lies behind within their accepted
    // depth, the shallowest penetration is the contact. A face the node only touches at an end
    // point from outside (e.g. a side face at a corner) is never chosen.
    //
    // Except that the face the node touched last step stays its contact while it is still a
    // candidate (the incremental search of node-to-surface contact: the last master segment first).
    // A node on a vertex lies behind both faces that meet there, equally deep to round-off where
    // the two meshes' nodes coincide (a flat interface meshed alike on both sides); the shallowest
    // of the two then flipped from step to step with round-off, each flip restarted the spring
    // from zero (below), and the lost forces wrinkled the interface: a wide confined flyer plate at
    // 2 km/s reached 11.6 GPa instead of its 17.9 GPa Hugoniot (test_wave_verification).
    const std::int64_t previous_face = touching_prev_[n] ? face_[n] : -1;
    int best = -1;
    bool kept = false;  // best is the previous face
    double best_xi = 0, best_gap = -std::numeric_limits<double>::max(), best_nr = 0, best_nz = 0;
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const int s = cell_items_[k];
      const int a = segs[s][0], b = segs[s][1];
      const double tr = nodes.r[b] - nodes.r[a], tz = nodes.z[b] - nodes.z[a];
      const double len2 = tr * tr + tz * tz;
      const double dr = xr - nodes.r[a], dz = xz - nodes.z[a];
      const double xi = (dr * tr + dz * tz) / len2;
      if (xi < -kEndTolerance || xi > 1.0 + kEndTolerance) continue;
      const double len = std::sqrt(len2);
      const double nr = tz / len, nz = -tr / len;  // outward normal: right of a -> b
      const double gap = dr * nr + dz * nz;
      if (gap > -segment_depth_[s] && gap < len) {
        // A node this close to a face it approaches may close at most `fraction` of the element
        // behind the face in one step (the local closing-speed limit, SPEC §9; face_extent).
        const double w = std::clamp(xi, 0.0, 1.0);
        const double closing = -((nodes.vr[n] - (1 - w) * nodes.vr[a] - w * nodes.vr[b]) * nr +
                                 (nodes.vz[n] - (1 - w) * nodes.vz[a] - w * nodes.vz[b]) * nz);
        if (closing > 0) local_dt_limit_ = std::min(local_dt_limit_, closing_fraction_ * segment_extent_[s] / closing);
      }
      if (gap >= 0.0 || -gap > segment_depth_[s] || kept) continue;
      const bool is_previous = face_key(a, b) == previous_face;
      if (!is_previous && gap <= best_gap) continue;
      kept = is_previous;
      best = s;
      best_xi = std::clamp(xi, 0.0, 1.0);
      best_gap = gap;
      best_nr = nr;
      best_nz = nz;
    }
    if (best < 0) continue;
    const int a = segs[best][0], b = segs[best][1];
    const double m_master = (1.0 - best_xi) * nodes.mass[a] + best_xi * nodes.mass[b];
    const double m_slave = nodes.mass[n];
    const double m_reduced = m_slave * m_master / (m_slave + m_master);
    const double wa = 1.0 - best_xi, wb = best_xi;
    // Incremental penalty: the normal force grows by k times the penetration increment,
    // F = max(0, F_prev + k (delta - delta_prev)). Work done on the spring is then exactly what it
    // gives back, however k changes with the step (k = s m*/dt^2 stiffens as a shock shortens dt),
    // and a node found already behind a face that did not exist before (exposed by conversion)
    // starts from zero force instead of releasing energy nobody stored (NUMERICS.md: ramp new
    // faces in). At first touch the increment is the node's own closing motion over the step.
    // The force is never carried from one face to another: at a corner it would push along a
    // normal whose compression never stored it (the Whipple and tiny-element contact runs stop
    // with "contact created energy").
    const double penetration = -best_gap;
    const std::int64_t face = face_key(a, b);
    // A new contact, or one that slid onto another face, starts a new spring (penalty_spring.hpp).
    // Normal dashpot while touching (a fraction of critical damping): calms the contact's own
    // chatter; its work is dissipated and booked with the contact energy.
    const double closing = -((nodes.vr[n] - wa * nodes.vr[a] - wb * nodes.vr[b]) * best_nr +
                             (nodes.vz[n] - wa * nodes.vz[a] - wb * nodes.vz[b]) * best_nz);
    const SpringState previous{normal_force_[n], last_penetration_[n]};
    bool same = touching_prev_[n] && face_[n] == face;
    // solver.contact_carry_angle_deg (off by default, issue 12): a node that slid onto a
    // neighbouring face (one sharing a node with its last) whose normal is within that angle of the
    // last one's keeps its spring, since the compression it stored lies along nearly the same normal.
    // Restarting it there drops the node's force to zero for a step wherever a surface slides over a
    // flat one, as the projectile's front does over the bumper (bench/bench_interface_noise).
    if (!same && touching_prev_[n] && face_nr_[n] * best_nr + face_nz_[n] * best_nz > carry_cos_)
      same = shares_a_node(face_[n], a, b);
    SpringState now;
    const double force =
        incremental_spring_force(same ? &previous : nullptr, now, penetration, closing,
                                 penalty_scale_ * m_reduced / (dt * dt), m_reduced, damping_ratio_, dt);
    touching_[n] = 1;
    face_[n] = face;
    face_nr_[n] = best_nr;
    face_nz_[n] = best_nz;
    normal_force_[n] = now.force;
    last_penetration_[n] = now.penetration;
    const double f_r = force * best_nr, f_z = force * best_nz;
    nodes.fr[n] += f_r;
    nodes.fz[n] += f_z;
    nodes.fr_contact[n] += f_r;
    nodes.fz_contact[n] += f_z;
    nodes.fr[a] -= wa * f_r;
    nodes.fz[a] -= wa * f_z;
    nodes.fr[b] -= wb * f_r;
    nodes.fz[b] -= wb * f_z;
    nodes.fr_contact[a] -= wa * f_r;
    nodes.fz_contact[a] -= wa * f_z;
    nodes.fr_contact[b] -= wb * f_r;
    nodes.fz_contact[b] -= wb * f_z;
    axial_force_by_part_[slave_part] += f_z;
    axial_force_by_part_[master_part] -= f_z;
    ++active;
  }
  return active;
}

int PenaltyContact::apply(NodeStore& nodes, double dt) {
  local_dt_limit_ = std::numeric_limits<double>::max();
  for (const auto& s : surfaces_)
    for (int n : s.nodes) {
      nodes.fr_contact[n] = 0;
      nodes.fz_contact[n] = 0;
    }
  if (touching_.size() != static_cast<std::size_t>(nodes.size())) {
    touching_.assign(nodes.size(), 0);
    normal_force_.assign(nodes.size(), 0.0);
    last_penetration_.assign(nodes.size(), 0.0);
    face_.assign(nodes.size(), -1);
    face_nr_.assign(nodes.size(), 0.0);
    face_nz_.assign(nodes.size(), 0.0);
  }
  touching_prev_.swap(touching_);
  touching_.assign(nodes.size(), 0);
  if (touching_prev_.size() != touching_.size()) touching_prev_.assign(nodes.size(), 0);
  const int parts = static_cast<int>(surfaces_.size());
  axial_force_by_part_.assign(parts, 0.0);
  std::vector<Box>& boxes = scratch_boxes_;
  boxes.resize(parts);
  for (int p = 0; p < parts; ++p) boxes[p] = bounding_box(nodes, p, 0.0);
  int active = 0;
  for (int master = 0; master < parts; ++master) {
    if (surfaces_[master].segments.empty()) continue;
    bool built = false;
    for (int slave = 0; slave < parts; ++slave) {
      if (slave == master || surfaces_[slave].nodes.empty()) continue;
      const Box& a = boxes[master];
      const Box& b = boxes[slave];
      if (a.r1 < b.r0 || b.r1 < a.r0 || a.z1 < b.z0 || b.z1 < a.z0) continue;  // cannot touch
      if (!built) {
        build_grid(nodes, master);
        built = true;
      }
      active += contact_pair(nodes, slave, master, dt);
    }
  }
  return active;
}

double PenaltyContact::time_step_limit(const NodeStore& nodes, double fraction) const {
  // Two limits: the local one found by the last apply() (node-face pairs in reach), and a global
  // guard so that no node can jump past the search reach of a face before it is seen: the fastest
  // surface nodes of two parts may close at most `fraction` of the parts' median surface element
  // (face_extent: the same for a narrow column and a wide plate of the same elements).
  const int parts = static_cast<int>(surfaces_.size());
  double limit = local_dt_limit_;
  if (parts < 2) return limit;
  std::vector<double>& speed = scratch_speed_;
  speed.assign(parts, 0.0);
  for (int p = 0; p < parts; ++p)
    for (int n : surfaces_[p].nodes) speed[p] = std::max(speed[p], std::hypot(nodes.vr[n], nodes.vz[n]));
  for (int a = 0; a < parts; ++a)
    for (int b = a + 1; b < parts; ++b) {
      const double closing = speed[a] + speed[b];
      const double length = std::min(median_extent_[a], median_extent_[b]);
      if (closing > 0 && length > 0) limit = std::min(limit, fraction * length / closing);
    }
  return limit;
}

}  // namespace hvi
