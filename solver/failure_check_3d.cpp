#include "failure_check_3d.hpp"

#include <algorithm>

#include "failure_check.hpp"

namespace hvi {

FailureCheck3::FailureCheck3(const State3& initial, const std::vector<PartModel>& models, bool molten_once_released)
    : models_(models), molten_once_released_(molten_once_released) {
  const HexElementStore& elems = initial.elems;
  const NodeStore3& nodes = initial.nodes;
  std::vector<NonlocalAverage::ElementBox> boxes(elems.size());
  for (int e = 0; e < elems.size(); ++e) {
    NonlocalAverage::ElementBox& b = boxes[e];
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = 1e30;
      b.hi[k] = -1e30;
    }
    for (int n : elems.nodes[e]) {
      const double p[3] = {nodes.x[n], nodes.y[n], nodes.z[n]};
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], p[k]);
        b.hi[k] = std::max(b.hi[k], p[k]);
        b.centre[k] += 0.125 * p[k];
      }
    }
  }
  std::vector<double> lengths;
  for (const PartModel& m : models) lengths.push_back(m.regularisation_length);
  average_ = NonlocalAverage(3, boxes, elems.part, elems.volume0, lengths);
}

void FailureCheck3::run(State3& s, FailedElements& failed) {
  HexElementStore& elems = s.elems;
  listed_.assign(elems.size(), 0);
  for (const FailedElements::Entry& entry : failed.entries()) listed_[entry.element] = 1;
  for (int e = 0; e < elems.size(); ++e) {
    if (!elems.alive[e] || listed_[e]) continue;
    if (s.dormant.any() && s.dormant.asleep(elems.part[e])) continue;
    const double damage = average_.averages(e) ? average_.mean(elems.damage, e) : elems.damage[e];
    const auto mode = material_point_failure(models_[elems.part[e]], damage, elems.volume0[e] / elems.volume[e],
                                             elems.temperature[e], elems.pressure[e], molten_once_released_);
    if (mode) failed.add(e, *mode, ConversionCause::failure_criterion);
  }
}

}  // namespace hvi
