#include "outcome.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace hvi {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNone = std::numeric_limits<double>::max();
// A tenth of a millimetre, far above contact penetrations and round-off and below every element
// size we use: material must be this far beyond the rear face to have crossed it, the plate body
// this far from the axis to be open at all, and two pieces of loose wall material no farther apart
// than this to be one piece.
constexpr double kMargin = 0.1e-3;
// Round-off allowed on the opening's diameter: a node the mesher places at 0.25 mm may read
// 0.2499... mm, and must still open 0.5 mm.
constexpr double kRoundOff = 1e-9;
// The wall must stay quiet this long after its kinetic energy peaked before it counts as settled.
constexpr double kSettleTime = 2e-6;

// What the classification reads of a state, in either formulation: nodes and particles as
// (r, z) about the impact axis with their axial velocity, elements by their corners, and the
// factor that turns the model's masses into the whole body's (2 pi for per-radian rings, 4 for a
// quarter model, 2 for a half model). The axisymmetric view reads the stores as they are, so its
// arithmetic is the one this file always did.
struct AxisymmetricView {
  const State& s;
  static constexpr int kCorners = 4;
  double full = kTwoPi;
  int nodes() const { return s.nodes.size(); }
  double r(int n) const { return s.nodes.r[n]; }
  double z(int n) const { return s.nodes.z[n]; }
  double vz(int n) const { return s.nodes.vz[n]; }
  double node_mass(int n) const { return s.nodes.mass[n]; }
  double speed2(int n) const { return s.nodes.vr[n] * s.nodes.vr[n] + s.nodes.vz[n] * s.nodes.vz[n]; }
  int elems() const { return s.elems.size(); }
  bool alive(int e) const { return s.elems.alive[e]; }
  int part(int e) const { return s.elems.part[e]; }
  double mass(int e) const { return s.elems.mass[e]; }
  const std::array<int, 4>& corners(int e) const { return s.elems.nodes[e]; }
  int particles() const { return s.particles.size(); }
  double p_r(int i) const { return s.particles.r[i]; }
  double p_z(int i) const { return s.particles.z[i]; }
  double p_vz(int i) const { return s.particles.vz[i]; }
  double p_mass(int i) const { return s.particles.mass[i]; }
  double p_extent(int i) const { return s.particles.nominal_radius[i]; }
  int p_part(int i) const { return s.particles.part[i]; }
  FailureMode p_mode(int i) const { return s.particles.mode[i]; }
};

// The 3D state about the z axis through the first contact point (x = y = 0).
struct View3 {
  const State3& s;
  static constexpr int kCorners = 8;
  double full = 4.0;
  int nodes() const { return s.nodes.size(); }
  double r(int n) const { return std::hypot(s.nodes.x[n], s.nodes.y[n]); }
  double z(int n) const { return s.nodes.z[n]; }
  double vz(int n) const { return s.nodes.vz[n]; }
  double node_mass(int n) const { return s.nodes.mass[n]; }
  double speed2(int n) const {
    return s.nodes.vx[n] * s.nodes.vx[n] + s.nodes.vy[n] * s.nodes.vy[n] + s.nodes.vz[n] * s.nodes.vz[n];
  }
  int elems() const { return s.elems.size(); }
  bool alive(int e) const { return s.elems.alive[e]; }
  int part(int e) const { return s.elems.part[e]; }
  double mass(int e) const { return s.elems.mass[e]; }
  const std::array<int, 8>& corners(int e) const { return s.elems.nodes[e]; }
  int particles() const { return s.particles.size(); }
  double p_r(int i) const { return std::hypot(s.particles.x[i], s.particles.y[i]); }
  double p_z(int i) const { return s.particles.z[i]; }
  double p_vz(int i) const { return s.particles.vz[i]; }
  double p_mass(int i) const { return s.particles.mass[i]; }
  double p_extent(int i) const { return s.particles.radius[i]; }
  int p_part(int i) const { return s.particles.part[i]; }
  FailureMode p_mode(int i) const { return s.particles.mode[i]; }
};

int part_index(const Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (scene.parts[i].name == name) return static_cast<int>(i);
  return -1;
}

// An element's centroid and its mean axial velocity (means of its nodes).
struct Centroid {
  double r = 0, z = 0, vz = 0;
};
template <class View>
Centroid centroid(const View& v, int e) {
  constexpr double w = 1.0 / View::kCorners;
  Centroid c;
  for (int n : v.corners(e)) {
    c.r += w * v.r(n);
    c.z += w * v.z(n);
    c.vz += w * v.vz(n);
  }
  return c;
}

// Half an element's size, as the largest distance from its centroid to a node: it covers the
// element's whole extent, sheared or stretched as a loose fragment may be.
template <class View>
double half_size(const View& v, int e, const Centroid& c) {
  double d = 0;
  for (int n : v.corners(e)) d = std::max(d, std::hypot(v.r(n) - c.r, v.z(n) - c.z));
  return d;
}

// The plate body now: its nearest approach to the axis (the opening's radius), its lowest point
// and that point's axial velocity (the bulge's tip), and its kinetic energy.
struct BodyShape {
  double min_r = kNone, min_z = kNone;  // kNone: nothing of the wall is held any more
  double rear_vz = 0;
  double kinetic_energy = 0;  // per radian
  bool exists() const { return min_r < kNone; }
};
template <class View>
BodyShape body_shape(const View& v, const std::vector<char>& body) {
  std::vector<char> body_node(v.nodes(), 0);
  for (int e = 0; e < v.elems(); ++e)
    if (body[e])
      for (int n : v.corners(e)) body_node[n] = 1;
  BodyShape b;
  for (int n = 0; n < v.nodes(); ++n) {
    if (!body_node[n]) continue;
    b.min_r = std::min(b.min_r, v.r(n));
    if (v.z(n) < b.min_z) {
      b.min_z = v.z(n);
      b.rear_vz = v.vz(n);
    }
    b.kinetic_energy += 0.5 * v.node_mass(n) * v.speed2(n);
  }
  return b;
}

// Material of other parts (particles, element centroids) beyond the rear face inside the opening's
// radius: it came through the opening (SPEC §5 "any material passing its rear face through such a
// hole"), whatever the opening's size. Its mass, count and deepest point; nullopt if none.
template <class View>
std::optional<OutcomeEvidence> material_through_opening(const Scene& scene, const View& v, int wall, double rear,
                                                        double opening_r) {
  OutcomeEvidence ev;
  double deepest = rear - kMargin;
  auto consider = [&](double r, double z, double m, int part) {
    if (part == wall || z >= rear - kMargin || r >= opening_r) return;
    ev.mass_g += v.full * m * 1e3;
    ++ev.count;
    if (z < deepest) {
      deepest = z;
      ev.r_mm = r * 1e3;
      ev.z_mm = z * 1e3;
      ev.material = scene.parts[part].name;
    }
  };
  for (int i = 0; i < v.particles(); ++i) consider(v.p_r(i), v.p_z(i), v.p_mass(i), v.p_part(i));
  for (int e = 0; e < v.elems(); ++e) {
    if (!v.alive(e) || v.part(e) == wall) continue;
    const Centroid c = centroid(v, e);
    consider(c.r, c.z, v.mass(e), v.part(e));
  }
  if (ev.count == 0) return {};
  ev.criterion = "material passed the wall's rear face through a hole";
  return ev;
}

// SPEC §5 perforation of a wall whose plate body has come off the axis: material has passed the
// rear face through the opening, or the opening itself is a through-hole of at least
// classify.min_hole_diameter (docs/measurements.md gives the reasons for both).
template <class View>
std::optional<OutcomeEvidence> perforation(const Scene& scene, const View& v, int wall, double rear, double opening_r) {
  std::optional<OutcomeEvidence> ev;
  if (2.0 * opening_r + kRoundOff >= scene.classify.min_through_opening)
    ev = material_through_opening(scene, v, wall, rear, opening_r);
  if (!ev && 2.0 * opening_r + kRoundOff >= scene.classify.min_hole_diameter) {
    ev = OutcomeEvidence{};
    ev->criterion = "hole through the wall's thickness";
    ev->material = scene.parts[wall].name;
    ev->r_mm = opening_r * 1e3;
    ev->z_mm = rear * 1e3;
  }
  if (ev) ev->hole_diameter_mm = 2e3 * opening_r;
  return ev;
}

// Union-find over the loose wall material, so that touching bits make one piece.
class DisjointSets {
 public:
  int add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

 private:
  std::vector<int> parent_;
};

// One bit of loose wall material: a particle or an element fragment.
struct LooseBit {
  double r, z, vz, mass;  // the model's mass (per radian in 2D)
  double extent;  // a particle's nominal radius, an element's half size
  bool particle;
};

// The wall's loose material: its element fragments not in the plate body and its particles (only
// those of fractured elements when classify.spall_needs_fracture). An element converted because it
// folded, was crushed or stalled the step (FailureMode::none) is a numerical removal, not a
// fracture; at the free rear face of a 4.4 mm plate such removals were the whole "spall" of
// 0.5 mm projectiles at every velocity. Every other mode is a fracture, whatever criterion it
// names. Element fragments sharing a node are joined into one set.
template <class View>
std::vector<LooseBit> loose_wall_bits(const Scene& scene, const View& v, int wall, const std::vector<char>& body,
                                      DisjointSets& sets) {
  std::vector<LooseBit> bits;
  std::vector<int> node_bit(v.nodes(), -1);
  for (int e = 0; e < v.elems(); ++e) {
    if (!v.alive(e) || v.part(e) != wall || body[e]) continue;
    const Centroid c = centroid(v, e);
    const int bit = sets.add();
    bits.push_back({c.r, c.z, c.vz, v.mass(e), half_size(v, e, c), false});
    for (int n : v.corners(e)) {
      if (node_bit[n] < 0) node_bit[n] = bit;
      else sets.unite(node_bit[n], bit);
    }
  }
  for (int i = 0; i < v.particles(); ++i) {
    if (v.p_part(i) != wall) continue;
    if (scene.classify.spall_needs_fracture && v.p_mode(i) == FailureMode::none) continue;
    sets.add();
    // The nominal radius, not the contact radius: that one starts at zero on conversion and is
    // fitted to the free space around the particle, while the nominal one is the particle's own
    // share of its element (half its cell's size), so neighbours from one element or from adjacent
    // elements touch. (A 3D sphere's radius is its nominal one.)
    bits.push_back({v.p_r(i), v.p_z(i), v.p_vz(i), v.p_mass(i), v.p_extent(i), true});
  }
  return bits;
}

// Joins each particle to every particle or element fragment it touches: centre-to-centre distance
// (an element's centroid) at most the two extents plus the margin. Elements join only through
// shared nodes (loose_wall_bits). A uniform grid of cells as wide as the longest reach keeps this
// to the neighbouring cells.
void join_touching_bits(const std::vector<LooseBit>& bits, DisjointSets& sets) {
  double max_extent = 0;
  for (const LooseBit& b : bits) max_extent = std::max(max_extent, b.extent);
  const double cell = 2.0 * max_extent + kMargin;
  auto cell_of = [&](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  auto key = [](std::int64_t i, std::int64_t j) { return (i << 32) ^ (j & 0xffffffff); };
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  for (int b = 0; b < static_cast<int>(bits.size()); ++b)
    grid[key(cell_of(bits[b].r), cell_of(bits[b].z))].push_back(b);
  for (int a = 0; a < static_cast<int>(bits.size()); ++a) {
    if (!bits[a].particle) continue;
    const std::int64_t ir = cell_of(bits[a].r), iz = cell_of(bits[a].z);
    for (std::int64_t dr = -1; dr <= 1; ++dr)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto found = grid.find(key(ir + dr, iz + dz));
        if (found == grid.end()) continue;
        for (int b : found->second) {
          if (bits[b].particle && b <= a) continue;  // each particle pair once
          const double reach = bits[a].extent + bits[b].extent + kMargin;
          if (std::hypot(bits[a].r - bits[b].r, bits[a].z - bits[b].z) <= reach) sets.unite(a, b);
        }
      }
  }
}

// A piece of loose wall material: its mass, mass-weighted axial position and velocity, and its
// farthest bit beyond the face.
struct Piece {
  double mass = 0, mz = 0, mvz = 0;  // the model's mass; mz, mvz: sums of m z and m vz
  int count = 0;
  double far_r = 0, far_z = kNone;
  double z() const { return mz / mass; }
  double vz() const { return mvz / mass; }
};

template <class View>
std::vector<Piece> loose_wall_pieces(const Scene& scene, const View& v, int wall, const std::vector<char>& body) {
  DisjointSets sets;
  const std::vector<LooseBit> bits = loose_wall_bits(scene, v, wall, body, sets);
  join_touching_bits(bits, sets);
  std::vector<int> piece_of(bits.size(), -1);
  std::vector<Piece> pieces;
  for (int b = 0; b < static_cast<int>(bits.size()); ++b) {
    const int root = sets.find(b);
    if (piece_of[root] < 0) {
      piece_of[root] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    Piece& p = pieces[piece_of[root]];
    const LooseBit& bit = bits[b];
    p.mass += bit.mass;
    p.mz += bit.mass * bit.z;
    p.mvz += bit.mass * bit.vz;
    ++p.count;
    if (bit.z < p.far_z) {
      p.far_r = bit.r;
      p.far_z = bit.z;
    }
  }
  return pieces;
}

// SPEC §5 spall: the heaviest piece of loose wall material whose centre is more than
// classify.spall_gap beyond the rear face, that moves away from it faster than the face itself, and
// that weighs at least classify.min_spall_mass (full ring). nullopt if there is none.
std::optional<OutcomeEvidence> detached_spall(const Scene& scene, const std::vector<Piece>& pieces, double rear,
                                              double rear_vz, double full) {
  const Piece* heaviest = nullptr;
  for (const Piece& p : pieces) {
    if (p.z() >= rear - scene.classify.spall_gap || p.vz() >= std::min(0.0, rear_vz)) continue;
    if (full * p.mass < scene.classify.min_spall_mass) continue;
    if (!heaviest || p.mass > heaviest->mass) heaviest = &p;
  }
  if (!heaviest) return {};
  OutcomeEvidence ev;
  ev.criterion = "wall material detached from its rear face, moving away";
  ev.mass_g = full * heaviest->mass * 1e3;
  ev.count = heaviest->count;
  ev.r_mm = heaviest->far_r * 1e3;
  ev.z_mm = heaviest->far_z * 1e3;
  return ev;
}
template <class View>
std::vector<char> plate_body_of(const Scene& scene, const View& v, int part) {
  const double edge = 0.999 * scene.parts[part].radius;
  std::vector<std::vector<int>> node_elems(v.nodes());
  std::vector<int> stack;
  std::vector<char> in_plate(v.elems(), 0);
  for (int e = 0; e < v.elems(); ++e) {
    if (v.part(e) != part || !v.alive(e)) continue;
    for (int n : v.corners(e)) {
      node_elems[n].push_back(e);
      if (v.r(n) >= edge && !in_plate[e]) {
        in_plate[e] = 1;
        stack.push_back(e);
      }
    }
  }
  while (!stack.empty()) {
    const int e = stack.back();
    stack.pop_back();
    for (int n : v.corners(e))
      for (int other : node_elems[n])
        if (!in_plate[other]) {
          in_plate[other] = 1;
          stack.push_back(other);
        }
  }
  return in_plate;
}
}  // namespace

std::vector<char> plate_body(const Scene& scene, const State& s, int part) {
  return plate_body_of(scene, AxisymmetricView{s}, part);
}

std::vector<char> plate_body(const Scene& scene, const State3& s, int part) {
  return plate_body_of(scene, View3{s}, part);
}

OutcomeMonitor::OutcomeMonitor(const Scene& scene, const State&) : scene_(scene) {
  wall_ = part_index(scene, scene.classify.wall);
  if (wall_ >= 0) rear_z0_ = scene.parts[wall_].front_z - scene.parts[wall_].thickness;
}

OutcomeMonitor::OutcomeMonitor(const Scene& scene, const State3&, double full_body_factor)
    : scene_(scene), full_(full_body_factor) {
  wall_ = part_index(scene, scene.classify.wall);
  if (wall_ >= 0) rear_z0_ = scene.parts[wall_].front_z - scene.parts[wall_].thickness;
}

std::optional<StopReason> OutcomeMonitor::check(const State& s) {
  return check_view(AxisymmetricView{s}, s.t - s.t_impact, s.t);
}

std::optional<StopReason> OutcomeMonitor::check(const State3& s, double t_impact) {
  View3 v{s};
  v.full = full_;
  return check_view(v, s.t - t_impact, s.t);
}

template <class View>
std::optional<StopReason> OutcomeMonitor::check_view(const View& v, double since_impact, double t) {
  if (wall_ < 0) return {};
  const double t_us = since_impact * 1e6;
  const std::vector<char> body = plate_body_of(scene_, v, wall_);
  const BodyShape shape = body_shape(v, body);
  if (shape.kinetic_energy > peak_wall_ke_) {
    peak_wall_ke_ = shape.kinetic_energy;
    peak_time_ = t;
  }
  const double rear = std::min(rear_z0_, shape.min_z);  // the rear face, bulged or not
  if (shape.exists()) last_opening_r_ = shape.min_r;

  // Only once the plate body has come off the axis (normal impact: an opening is centred on it)
  // can the wall be perforated.
  if (!perforation_ && shape.exists() && shape.min_r > kMargin) {
    perforation_ = perforation(scene_, v, wall_, rear, shape.min_r);
    if (perforation_) perforation_->time_us = t_us;
  }
  if (!spall_) {
    spall_ = detached_spall(scene_, loose_wall_pieces(scene_, v, wall_, body), rear, shape.rear_vz, v.full);
    if (spall_) {
      spall_->material = scene_.parts[wall_].name;
      spall_->time_us = t_us;
    }
  }

  if (!scene_.classify.stop_when_decided) return {};
  if (perforation_) return StopReason::perforation;
  // Settled: the wall was hit, and its kinetic energy has decayed to a small fraction of its peak
  // for a while (SPEC §5: "the rear wall's kinetic energy has decayed").
  if (peak_wall_ke_ > 0 && shape.kinetic_energy < scene_.classify.settled_fraction * peak_wall_ke_ &&
      t - peak_time_ > kSettleTime)
    return StopReason::wall_settled;
  return {};
}

Outcome OutcomeMonitor::outcome() const {
  if (perforation_) return Outcome::perforation;
  if (spall_) return Outcome::spall;
  return Outcome::no_failure;
}

std::optional<OutcomeEvidence> OutcomeMonitor::evidence() const {
  if (perforation_) return perforation_;
  if (!spall_) return spall_;
  // A spalled wall's evidence also says how open it was at the end: 0 if the plate still reaches
  // the axis, else the diameter of an opening that was no perforation (narrower than
  // classify.min_hole_diameter, and nothing passed through it).
  OutcomeEvidence e = *spall_;
  e.hole_diameter_mm = 2e3 * last_opening_r_;
  return e;
}

}  // namespace hvi
