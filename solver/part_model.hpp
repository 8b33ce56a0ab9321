#pragma once
// A part's material models, built once from its scene entry: what the constitutive update, the
// failure criteria and the initial sound speed read for every element of the part.
#include <vector>

#include "equation_of_state.hpp"
#include "scene.hpp"
#include "strength.hpp"

namespace hvi {

struct PartModel {
  EosModel eos;
  StrengthModel strength;
  double density0 = 0;
  double shear_modulus = 0;
  double cockcroft_latham_wc = 0;  // Pa
  double critical_temperature = 0;  // K
  double regularisation_length = 0;  // m (0: local failure criteria)
  double specific_heat = 0;  // J/(kg K), for the shock heating of the temperature
};

// One model per scene part, in scene order.
std::vector<PartModel> part_models(const Scene& scene);
std::vector<PartModel> part_models(const std::vector<PartSpec>& parts);  // the 3D scenes' parts

}  // namespace hvi
