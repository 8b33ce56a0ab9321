#pragma once
// One scene run in the 3D formulation (issue 15), reported as a RunResult like the axisymmetric
// run: status, steps, the energy ledger and its error, the axial momentum error, conversions,
// wall time and cost, and the measurements the 3D path has (residual and centre-of-mass velocity,
// hole diameter, converted share) and the outcome of a shield scene (outcome.hpp's SPEC §5
// criteria on the 3D state, with its early stop). Not yet in 3D: field output and pictures (left
// out with a warning), the debris-cloud diameter and the momentum budget.
#include "run_result.hpp"
#include "scene.hpp"
#include "solver.hpp"

namespace hvi {

RunResult run_3d(const Scene& scene, const RunOptions& options);

}  // namespace hvi
