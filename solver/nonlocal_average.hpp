#pragma once
// Non-local averaging over a material length (issue 12): the failure criteria of an element read
// the volume-weighted mean of a field over a square window of side l (the part's
// regularisation_length) centred on the element, in the reference configuration. Each
// neighbour's weight is the fraction of its (reference) bounding box inside the window times its
// ring volume; the window overlaps no neighbour once the element is at least l wide, so meshes
// at or coarser than l stay local, and a finer mesh averages over the same physical area as an
// element of size l would (Pijaudier-Cabot & Bazant, J. Eng. Mech. 113 (1987) 1512, with a
// top-hat window: the damage is evaluated on a fixed length instead of one element).
#include <vector>

#include "state.hpp"

namespace hvi {

class NonlocalAverage {
 public:
  NonlocalAverage() = default;
  // Neighbourhoods of every element of a part with length > 0 (per part, in scene order), built
  // from the state's current (reference) geometry. Elements of other parts are never neighbours.
  NonlocalAverage(const State& s, const std::vector<double>& length_per_part);

  // The same for any formulation: each element's reference bounding box and centre (the first
  // `dims` coordinates: 2 in r-z, 3 in 3D; the window is a square or a cube of side l), its part
  // and its reference volume (the weight's measure).
  struct ElementBox {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, centre[3] = {0, 0, 0};
  };
  NonlocalAverage(int dims, const std::vector<ElementBox>& boxes, const std::vector<int>& part,
                  const std::vector<double>& volume0, const std::vector<double>& length_per_part);

  // True when element e averages over neighbours; otherwise its own value is the average.
  bool averages(int e) const { return offset_[e + 1] > offset_[e]; }

  // Weighted mean of field over e's neighbourhood (all neighbours: a removed element keeps the
  // damage it failed with, so a crack's tip still sees the crack).
  double mean(const std::vector<double>& field, int e) const;

  // Neighbours of e (itself included), for tests and diagnostics.
  int neighbour_count(int e) const { return offset_[e + 1] - offset_[e]; }
  long total_neighbours() const { return static_cast<long>(neighbour_.size()); }

 private:
  std::vector<int> offset_{0};  // CSR: neighbours of e are [offset_[e], offset_[e+1])
  std::vector<int> neighbour_;
  std::vector<double> weight_;
};

}  // namespace hvi
