#pragma once
// Measurements a run reports (SPEC §4), from its final state.
#include <vector>

#include "run_result.hpp"
#include "scene.hpp"
#include "state.hpp"

namespace hvi {
Measurements measure(const Scene& scene, const State& s);

// A bit of projectile material for SPEC §4's velocities: its advance along the impact direction,
// its mass and its velocity along that direction.
struct MassPiece {
  double advance, mass, velocity;
};
// The mass-weighted mean velocity of the leading half of `mass` (the pieces' total), ordered by
// advance; the piece that straddles the half counts with the share of its mass inside it. Sorts
// `pieces`. Both formulations' residual velocity (measurements.cpp, measurements_3d.cpp).
double leading_half_velocity(std::vector<MassPiece>& pieces, double mass);
}  // namespace hvi
