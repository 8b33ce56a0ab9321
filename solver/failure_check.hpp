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
