#pragma once
// Node-to-surface penalty contact between solid parts (SPEC §1), two-way: every surface node of
// one part is checked against the boundary segments of every other part it may touch.
// Force per radian on a penetrating node, incremental: F = max(0, F_prev + k d(delta)) along the
// face normal, k = s m* / dt^2 (LS-DYNA SOFT=1-like soft constraint; m* the reduced mass of node
// and face point), so the contact oscillator has omega dt = sqrt(s) whatever the masses, and the
// incremental form keeps the spring's energy exact while k follows dt.
// The equal and opposite force goes to the segment's two nodes by their linear shape functions,
// so momentum is conserved exactly.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "stores.hpp"

namespace hvi {

struct ContactSurface {
  std::vector<std::array<int, 2>> segments;  // boundary edges, interior on the left of a -> b
  // Per segment, the other two nodes of the element behind it (c, d: a, b, c, d counter-clockwise),
  // so that the element's depth across the face can be measured on the current geometry.
  std::vector<std::array<int, 2>> behind;
  std::vector<int> nodes;  // nodes on those edges
};

class PenaltyContact {
 public:
  // carry_angle_deg: solver.contact_carry_angle_deg (0: a node's spring restarts on every new face).
  PenaltyContact(const NodeStore& nodes, const ElementStore& elems, int num_parts, double penalty_scale,
                 double damping_ratio, double closing_fraction, double carry_angle_deg = 0.0);

  // Adds contact forces to nodes.fr/fz and records them in fr_contact/fz_contact (which it zeroes
  // first for the surface nodes). dt is the step about to be taken. Returns the number of penetrating nodes.
  int apply(NodeStore& nodes, double dt);

  // The step limit from closing speed (SPEC §9: closing speed exceeds the wave speed): no node
  // closes more than `fraction` of the element behind a nearby face it approaches in one step, nor,
  // as a guard, of the median such element of a part it may meet. An element's size here is its
  // smaller extent, min(face length, depth area/length) (face_extent).
  double time_step_limit(const NodeStore& nodes, double fraction) const;

  // Called after elements convert: faces newly exposed become contact faces.
  void rebuild_surfaces(const NodeStore& nodes, const ElementStore& elems);

  const ContactSurface& surface(int part) const { return surfaces_[part]; }
  // Axial contact force on each part in the last apply() (per radian, the sum over its nodes):
  // what the other parts pushed it with. Equal and opposite pairs, so it sums to zero over parts.
  const std::vector<double>& axial_force_by_part() const { return axial_force_by_part_; }
  int num_parts() const { return static_cast<int>(surfaces_.size()); }

 private:
  struct Box {
    double r0, r1, z0, z1;
  };
  Box bounding_box(const NodeStore& nodes, int part, double pad) const;
  void build_grid(const NodeStore& nodes, int part);
  int contact_pair(NodeStore& nodes, int slave_part, int master_part, double dt);

  std::vector<ContactSurface> surfaces_;
  std::vector<std::array<int, 4>> edge_neighbor_;
  std::vector<char> on_surface_;
  // per slave node: in contact this step / last step, its normal force and penetration
  std::vector<std::uint8_t> touching_, touching_prev_;
  std::vector<double> normal_force_, last_penetration_;
  // The face each node touched, by its two node ids (a << 32 | b): segment indices change
  // whenever the surfaces are rebuilt, node ids never do.
  std::vector<std::int64_t> face_;
  std::vector<double> face_nr_, face_nz_;  // and that face's outward normal
  double penalty_scale_;
  double damping_ratio_;
  double closing_fraction_;
  double carry_cos_;  // cos of the carry angle; above 1 when off
  double local_dt_limit_ = std::numeric_limits<double>::max();
  std::vector<double> median_extent_;  // per part: median face_extent over its faces
  std::vector<double> axial_force_by_part_;
  mutable std::vector<double> scratch_speed_;
  // bucket grid over the master surface being searched (rebuilt per part per step, no allocation
  // once warm): cells of size cell_, segments binned by their padded bounding box (CSR layout)
  double cell_ = 0, grid_r0_ = 0, grid_z0_ = 0;
  int grid_nr_ = 0, grid_nz_ = 0;
  std::vector<int> cell_start_, cell_items_;
  std::vector<double> segment_depth_;  // per segment of the current master: largest accepted penetration
  std::vector<double> segment_extent_;  // per segment of the current master: face_extent
  std::vector<int> scratch_fill_;
  std::vector<Box> scratch_boxes_;
};

}  // namespace hvi
