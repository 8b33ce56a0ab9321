#include "part_model.hpp"

namespace hvi {

std::vector<PartModel> part_models(const Scene& scene) { return part_models(scene.parts); }

std::vector<PartModel> part_models(const std::vector<PartSpec>& parts) {
  std::vector<PartModel> models;
  for (const auto& part : parts) {
    PartModel m;
    m.eos = EosModel::from(part.material, part.eos);
    m.strength = StrengthModel::from(part.material, part.strength);
    m.density0 = part.material.density;
    m.shear_modulus = part.material.shear_modulus();
    m.cockcroft_latham_wc = part.material.cockcroft_latham_wc;
    m.critical_temperature = part.material.critical_temperature;
    m.regularisation_length = part.material.regularisation_length;
    m.specific_heat = part.material.specific_heat;
    models.push_back(m);
  }
  return models;
}

}  // namespace hvi
