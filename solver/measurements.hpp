#pragma once
// Measurements a run reports (SPEC §4), from its final state.
#include "run_result.hpp"

namespace hvi {
class Simulation;
Measurements measure(const Simulation& sim);
}  // namespace hvi
