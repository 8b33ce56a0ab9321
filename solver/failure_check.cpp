#include "failure_check.hpp"

#include "failure.hpp"

namespace hvi {

namespace {
std::vector<double> lengths(const std::vector<PartModel>& models) {
  std::vector<double> l;
  for (const PartModel& m : models) l.push_back(m.regularisation_length);
  return l;
}
}  // namespace

FailureCheck::FailureCheck(const State& initial, const std::vector<PartModel>& models, bool molten_once_released)
    : models_(models), molten_once_released_(molten_once_released), average_(initial, lengths(models)) {}

void FailureCheck::run(State& s, FailedElements& failed) {
  ElementStore& elems = s.elems;
  const int ne = elems.size();
  listed_.assign(ne, 0);
  for (const FailedElements::Entry& entry : failed.entries()) listed_[entry.element] = 1;
  const bool any_dormant = s.dormant.any();
  for (int e = 0; e < ne; ++e) {
    if (!elems.alive[e] || listed_[e]) continue;
    if (any_dormant && s.dormant.asleep(elems.part[e])) continue;
    const double damage = average_.averages(e) ? average_.mean(elems.damage, e) : elems.damage[e];
    const auto mode = element_failure(models_[elems.part[e]], damage, elems.volume0[e] / elems.volume[e],
                                      elems.temperature[e], elems.pressure[e], molten_once_released_);
    if (!mode) continue;
    failed.add(e, *mode, ConversionCause::failure_criterion);
  }
}

}  // namespace hvi
