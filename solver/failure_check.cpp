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
    const PartModel& model = models_[elems.part[e]];
    const double damage = average_.averages(e) ? average_.mean(elems.damage, e) : elems.damage[e];
    const double eta = elems.volume0[e] / elems.volume[e];
    // The melt line only rises with compression (Tc(eta) >= Tc for eta >= 1): a compressed or
    // unstrained element below Tc and short of full damage cannot fail, and the exp/pow of
    // critical_temperature_at is left out of this per-element, per-step loop.
    if (damage < 1.0 && eta >= 1.0 && elems.temperature[e] < model.critical_temperature) continue;
    const bool gruneisen = model.eos.kind == EosKind::mie_gruneisen;
    const double tc =
        critical_temperature_at(model.critical_temperature, eta, gruneisen ? model.eos.gamma0 : 0.0, model.eos.a);
    const auto mode = failure_criterion(damage, elems.temperature[e], tc);
    if (!mode) continue;
    // With solver.molten_conversion "released", a molten element still under pressure keeps that
    // pressure's work for its neighbours: a DES ring made of it now would fly off with the
    // velocity it has at the shock front and none of the release that spreads a debris cloud
    // (docs/solver.md "Molten elements convert once released").
    if (*mode == FailureMode::temperature && molten_once_released_ && elems.pressure[e] > 0.0) continue;
    failed.add(e, *mode, ConversionCause::failure_criterion);
  }
}

}  // namespace hvi
