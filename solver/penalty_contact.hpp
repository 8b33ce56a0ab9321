#pragma once
// Node-to-surface penalty contact between solid parts (SPEC §1), two-way: every surface node of
// one part is checked against the boundary segments of every other part it may touch.
// Force per radian on a penetrating node: F = k delta n, k = s m* / dt^2 (LS-DYNA SOFT=1-like
// soft constraint; m* the reduced mass of node and segment point), so the contact oscillator has
// omega dt = sqrt(s) whatever the masses. The current dt is used: with a fixed reference step, a
// shock that shortens the step (2 km/s flyer plate) softened the contact until nodes passed the
// accepted depth and went through.
// The equal and opposite force goes to the segment's two nodes by their linear shape functions,
// so momentum is conserved exactly.
#include <array>
#include <vector>

#include "state.hpp"

namespace hvi {

struct ContactSurface {
  std::vector<std::array<int, 2>> segments;  // boundary edges, interior on the left of a -> b
  std::vector<int> nodes;                    // nodes on those edges
};

class PenaltyContact {
 public:
  PenaltyContact(const NodeStore& nodes, const ElementStore& elems, int num_parts, double penalty_scale);

  // Adds contact forces to nodes.fr/fz and records them in fr_contact/fz_contact (which it zeroes
  // first for the surface nodes). dt is the step about to be taken. Returns the number of penetrating nodes.
  int apply(NodeStore& nodes, double dt);

  // The step limit from closing speed: no node closes more than `fraction` of the shortest segment
  // of a surface it may touch in one step (SPEC §9: closing speed exceeds the wave speed).
  double time_step_limit(const NodeStore& nodes, double fraction) const;

  const ContactSurface& surface(int part) const { return surfaces_[part]; }

 private:
  struct Box { double r0, r1, z0, z1; };
  Box bounding_box(const NodeStore& nodes, int part, double pad) const;
  void build_grid(const NodeStore& nodes, int part);
  int contact_pair(NodeStore& nodes, int slave_part, int master_part, double dt);

  std::vector<ContactSurface> surfaces_;
  double penalty_scale_;
  // bucket grid over the master surface being searched (rebuilt per part per step, no allocation
  // once warm): cells of size cell_, segments binned by their padded bounding box (CSR layout)
  double cell_ = 0, grid_r0_ = 0, grid_z0_ = 0;
  int grid_nr_ = 0, grid_nz_ = 0;
  std::vector<int> cell_start_, cell_items_;
  std::vector<double> segment_depth_;  // per segment of the current master: largest accepted penetration
  std::vector<int> scratch_fill_;
  std::vector<Box> scratch_boxes_;
};

}  // namespace hvi
