#pragma once
// Phase 4b of a cycle, after the element update: the failure criteria (failure.hpp) of every live
// element, its damage read through the non-local average over its part's material length
// (nonlocal_average.hpp) once every element's damage is at n+1. Failed elements are listed for conversion
// after any the update's safeguards listed.
#include <cstdint>
#include <optional>
#include <vector>

#include "conversion.hpp"
#include "failure.hpp"
#include "nonlocal_average.hpp"
#include "part_model.hpp"
#include "state.hpp"

namespace hvi {

// Whether a material point fails now, and how (SPEC §1): its regularised damage, its density
// ratio eta = V0 / V, temperature and pressure; the same for every formulation.
inline std::optional<FailureMode> element_failure(const PartModel& model, double damage, double eta, double temperature,
                                                  double pressure, bool molten_once_released) {
  // The melt line only rises with compression (Tc(eta) >= Tc for eta >= 1): a compressed or
  // unstrained element below Tc and short of full damage cannot fail, and the exp/pow of
  // critical_temperature_at is left out of this per-element, per-step loop.
  if (damage < 1.0 && eta >= 1.0 && temperature < model.critical_temperature) return std::nullopt;
  const bool gruneisen = model.eos.kind == EosKind::mie_gruneisen;
  const double tc =
      critical_temperature_at(model.critical_temperature, eta, gruneisen ? model.eos.gamma0 : 0.0, model.eos.a);
  const auto mode = failure_criterion(damage, temperature, tc);
  // With solver.molten_conversion "released", a molten element still under pressure keeps that
  // pressure's work for its neighbours: a DES particle made of it now would fly off with the
  // velocity it has at the shock front and none of the release that spreads a debris cloud
  // (docs/solver.md "Molten elements convert once released").
  if (mode && *mode == FailureMode::temperature && molten_once_released && pressure > 0.0) return std::nullopt;
  return mode;
}

class FailureCheck {
 public:
  FailureCheck() = default;
  // Neighbourhoods from the state's reference geometry (the initial state). With
  // molten_once_released an element past its critical temperature is listed only once its
  // pressure is <= 0 (solver.molten_conversion "released"); until then it stays a (strengthless)
  // element and releases its pressure into its neighbours.
  FailureCheck(const State& initial, const std::vector<PartModel>& models, bool molten_once_released = false);

  void run(State& s, FailedElements& failed);

  const NonlocalAverage& neighbourhoods() const { return average_; }

 private:
  std::vector<PartModel> models_;
  bool molten_once_released_ = false;
  NonlocalAverage average_;
  std::vector<std::uint8_t> listed_;  // scratch: elements the update's safeguards already listed
};

}  // namespace hvi
