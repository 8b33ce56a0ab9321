#include "dormant_parts.hpp"

#include <algorithm>
#include <cmath>

namespace hvi {

namespace {
// What the dormancy reads of the nodes and particles, in either formulation: (r, z) about the
// axis, the speed, the part and the mass. The axisymmetric views read the stores as they are, so
// the arithmetic is what this file always did.
struct Nodes2 {
  const NodeStore& n;
  int size() const { return n.size(); }
  double r(int i) const { return n.r[i]; }
  double z(int i) const { return n.z[i]; }
  bool moving(int i) const { return n.vr[i] != 0.0 || n.vz[i] != 0.0; }
  double speed(int i) const { return std::hypot(n.vr[i], n.vz[i]); }
  int part(int i) const { return n.part[i]; }
  double mass(int i) const { return n.mass[i]; }
};
struct Particles2 {
  const ParticleStore& p;
  int size() const { return p.size(); }
  double r(int i) const { return p.r[i]; }
  double z(int i) const { return p.z[i]; }
  double speed(int i) const { return std::hypot(p.vr[i], p.vz[i]); }
};
struct Nodes3 {
  const NodeStore3& n;
  int size() const { return n.size(); }
  double r(int i) const { return std::hypot(n.x[i], n.y[i]); }
  double z(int i) const { return n.z[i]; }
  bool moving(int i) const { return n.vx[i] != 0.0 || n.vy[i] != 0.0 || n.vz[i] != 0.0; }
  double speed(int i) const { return std::sqrt(n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i] + n.vz[i] * n.vz[i]); }
  int part(int i) const { return n.part[i]; }
  double mass(int i) const { return n.mass[i]; }
};
struct Particles3 {
  const ParticleStore3& p;
  int size() const { return p.size(); }
  double r(int i) const { return std::hypot(p.x[i], p.y[i]); }
  double z(int i) const { return p.z[i]; }
  double speed(int i) const { return std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]); }
};
}  // namespace

template <class NodeView>
void DormantParts::init_from(bool enabled, const NodeView& nodes, int num_parts) {
  flags_.assign(num_parts, 0);
  boxes_.assign(num_parts, {1e300, -1e300, 1e300, -1e300});
  count_ = 0;
  if (!enabled) return;
  std::vector<char> moving(num_parts, 0);
  for (int n = 0; n < nodes.size(); ++n) {
    const int p = nodes.part(n);
    if (nodes.moving(n)) moving[p] = 1;
    Box& b = boxes_[p];
    b.r0 = std::min(b.r0, nodes.r(n));
    b.r1 = std::max(b.r1, nodes.r(n));
    b.z0 = std::min(b.z0, nodes.z(n));
    b.z1 = std::max(b.z1, nodes.z(n));
  }
  for (int p = 0; p < num_parts; ++p) {
    if (moving[p]) continue;
    flags_[p] = 1;
    ++count_;
  }
}

template <class NodeView, class ParticleView>
std::vector<int> DormantParts::wake_from(const NodeView& nodes, const ParticleView& particles, double dt_first,
                                         double mesh_size) {
  std::vector<int> woken;
  double v_max = 0;
  for (int n = 0; n < nodes.size(); ++n)
    if (!flags_[nodes.part(n)]) v_max = std::max(v_max, nodes.speed(n));
  for (int i = 0; i < particles.size(); ++i) v_max = std::max(v_max, particles.speed(i));
  const double reach = 10.0 * v_max * 2.0 * dt_first + 2.0 * mesh_size + 1e-6;
  for (int p = 0; p < static_cast<int>(flags_.size()); ++p) {
    if (!flags_[p]) continue;
    const Box& b = boxes_[p];
    auto near = [&](double r, double z) {
      return r > b.r0 - reach && r < b.r1 + reach && z > b.z0 - reach && z < b.z1 + reach;
    };
    bool wake = false;
    for (int n = 0; n < nodes.size() && !wake; ++n)
      if (nodes.part(n) != p && !flags_[nodes.part(n)] && nodes.mass(n) > 0.0 && near(nodes.r(n), nodes.z(n)))
        wake = true;
    for (int i = 0; i < particles.size() && !wake; ++i)
      if (near(particles.r(i), particles.z(i))) wake = true;
    if (!wake) continue;
    flags_[p] = 0;
    --count_;
    woken.push_back(p);
  }
  return woken;
}

void DormantParts::init(bool enabled, const NodeStore& nodes, int num_parts) {
  init_from(enabled, Nodes2{nodes}, num_parts);
}
void DormantParts::init(bool enabled, const NodeStore3& nodes, int num_parts) {
  init_from(enabled, Nodes3{nodes}, num_parts);
}
std::vector<int> DormantParts::wake(const NodeStore& nodes, const ParticleStore& particles, double dt_first,
                                    double mesh_size) {
  return wake_from(Nodes2{nodes}, Particles2{particles}, dt_first, mesh_size);
}
std::vector<int> DormantParts::wake(const NodeStore3& nodes, const ParticleStore3& particles, double dt_first,
                                    double mesh_size) {
  return wake_from(Nodes3{nodes}, Particles3{particles}, dt_first, mesh_size);
}

}  // namespace hvi
