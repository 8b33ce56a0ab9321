#pragma once
// Dormant parts (SPEC §9: no stepping of parts that nothing touches yet). A part at rest and
// unstressed, with no other material within reach of its bounding box, is left out of the element
// and node loops; it is exactly in its initial state, so skipping it changes nothing. It wakes,
// for good, once any foreign material comes within reach.
#include <vector>

#include "stores.hpp"
#include "stores_3d.hpp"

namespace hvi {

class DormantParts {
 public:
  // Candidates: parts whose every node is at rest (the initial stress is zero everywhere). With
  // enabled false no part is ever dormant.
  void init(bool enabled, const NodeStore& nodes, int num_parts);
  // The same in 3D (issue 15): the parts' boxes in (r, z) about the z axis, r = sqrt(x^2 + y^2), a
  // bound that never misses material within reach.
  void init(bool enabled, const NodeStore3& nodes, int num_parts);

  bool any() const { return count_ > 0; }
  bool asleep(int part) const { return flags_[part] != 0; }

  // Wakes every dormant part that material of an awake part (or any particle) approaches, and
  // returns those parts. Reach: what the fastest material closes in 10 steps of at most twice
  // dt_first (the step cap), plus two elements, so a part is awake (integrated, its surfaces
  // loaded) well before any contact force can act on it.
  std::vector<int> wake(const NodeStore& nodes, const ParticleStore& particles, double dt_first, double mesh_size);
  std::vector<int> wake(const NodeStore3& nodes, const ParticleStore3& particles, double dt_first, double mesh_size);

 private:
  // The two formulations through their (r, z, speed) views (dormant_parts.cpp).
  template <class NodeView>
  void init_from(bool enabled, const NodeView& nodes, int num_parts);
  template <class NodeView, class ParticleView>
  std::vector<int> wake_from(const NodeView& nodes, const ParticleView& particles, double dt_first, double mesh_size);
  struct Box {
    double r0, r1, z0, z1;
  };
  std::vector<char> flags_;  // per part
  std::vector<Box> boxes_;  // per part
  int count_ = 0;
};

}  // namespace hvi
