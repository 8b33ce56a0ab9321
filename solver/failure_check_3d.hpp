#pragma once
// The failure check of failure_check.hpp for the 3D formulation (issue 15): every live hexahedron's
// criteria (material_point_failure, shared) with its damage averaged over a cube of side l, the part's
// material length, in the reference configuration (NonlocalAverage in 3D).
#include <cstdint>
#include <vector>

#include "conversion.hpp"
#include "nonlocal_average.hpp"
#include "part_model.hpp"
#include "state_3d.hpp"

namespace hvi {

class FailureCheck3 {
 public:
  FailureCheck3() = default;
  FailureCheck3(const State3& initial, const std::vector<PartModel>& models, bool molten_once_released);
  void run(State3& s, FailedElements& failed);
  const NonlocalAverage& neighbourhoods() const { return average_; }

 private:
  std::vector<PartModel> models_;
  bool molten_once_released_ = false;
  NonlocalAverage average_;
  std::vector<std::uint8_t> listed_;
};

}  // namespace hvi
