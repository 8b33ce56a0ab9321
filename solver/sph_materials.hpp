#pragma once
// The material models of SPH particles (issue 13): an SPH particle continues its element's
// material point. One that a failure criterion converted (Cockcroft–Latham or temperature) is
// fractured material; one that a distortion safeguard converted (a folded, crushed or stalled
// element, conversion.hpp ConversionCause) did not fail: it keeps the element's own models —
// strength, tension down to the spall strength, damage — until the same criteria fracture it
// (sph_axisymmetric.cpp), as LS-DYNA's adaptive FEM-to-SPH conversion keeps the solid's material
// in the particles it makes (*DEFINE_ADAPTIVE_SOLID_TO_SPH). docs/solver.md "Intact SPH particles".
#include <vector>

#include "part_model.hpp"
#include "sph_particles.hpp"

namespace hvi {

// Fractured material keeps its pressure in compression and carries neither tension nor shear
// (Benz & Asphaug, Icarus 107, 98, 1994: fully damaged material has no deviatoric stress and
// p >= 0). The EOS is cut at zero tension (EosModel::no_tension), the strength is gone (elastic
// with G = 0, so the deviator stays at the zero it starts from), and the sound speed is the bulk one.
inline PartModel fractured_model(PartModel m) {
  m.eos.no_tension = true;
  m.strength.kind = StrengthKind::elastic;
  m.strength.shear_modulus = 0.0;
  m.shear_modulus = 0.0;
  return m;
}

// Each part's two models, the particle's flag choosing between them.
struct SphMaterials {
  std::vector<PartModel> intact, fractured;

  explicit SphMaterials(const std::vector<PartModel>& models) : intact(models) {
    for (const PartModel& m : models) fractured.push_back(fractured_model(m));
  }
  const PartModel& of(const SphParticleStore& P, int i) const {
    return P.fractured[i] ? fractured[P.part[i]] : intact[P.part[i]];
  }
};

}  // namespace hvi
