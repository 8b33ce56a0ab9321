#pragma once
// A scene (scene.hpp) in the 3D formulation (issue 15): its sphere and plates meshed in 3D as the
// quarter model of a normal impact (symmetry planes x = 0 and y = 0) or, when the projectile is
// oblique, the half model y >= 0 with the velocity tilted in the x-z plane; the plates' held rims,
// the same materials, solver settings and end time.
#include "scene.hpp"
#include "simulation_3d.hpp"

namespace hvi {

// Throws std::invalid_argument naming the part whose shape has no 3D mesh (blocks: the tests build
// their own 3D boxes).
Scene3 scene_3d(const Scene& scene);

// The 3D run's time of first contact (s): the sphere's gap along the normal over its normal speed.
double time_of_impact_3d(const Scene& scene);

// How much of the body the 3D model holds: 4 for the quarter model of a normal impact, 2 for the
// half model of an oblique one (the factor from the model's masses to the whole body's).
double full_body_factor_3d(const Scene& scene);

}  // namespace hvi
