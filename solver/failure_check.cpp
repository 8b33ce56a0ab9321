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
  auto regularised_damage = [&](int e) {
    return average_.averages(e) ? average_.mean(elems.damage, e) : elems.damage[e];
  };
  // An element a safeguard listed converts without a criterion; an SPH particle made of it
  // continues its damage as the criterion would have read it (sph_materials.hpp).
  for (std::size_t k = 0; k < failed.entries().size(); ++k) {
    const int e = failed.entries()[k].element;
    listed_[e] = 1;
    failed.set_damage(k, regularised_damage(e));
  }
  const bool any_dormant = s.dormant.any();
  for (int e = 0; e < ne; ++e) {
    if (!elems.alive[e] || listed_[e]) continue;
    if (any_dormant && s.dormant.asleep(elems.part[e])) continue;
    const double damage = regularised_damage(e);
    const auto mode = material_point_failure(models_[elems.part[e]], damage, elems.volume0[e] / elems.volume[e],
                                             elems.temperature[e], elems.pressure[e], molten_once_released_);
    if (!mode) continue;
    failed.add(e, *mode, ConversionCause::failure_criterion, damage);
  }
}

}  // namespace hvi
