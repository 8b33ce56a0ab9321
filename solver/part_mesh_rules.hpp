#pragma once
// The sizes each part is meshed at, shared by the axisymmetric mesher (mesher.cpp), the 3D mesher
// (scene_3d.cpp) and the cost estimate (campaign/run_cost.cpp), so that an estimate counts the
// mesh a run builds.
#include "scene.hpp"

namespace hvi {

// The sphere's element size: mesh.projectile_size_mm where given, else the scene's.
inline double sphere_mesh_size(const MeshSpec& mesh) {
  return mesh.projectile_size > 0 ? mesh.projectile_size : mesh.size;
}

// Radius of a plate's uniform fine zone: mesh.fine_radius_mm where given, else 1.5 projectile
// diameters (the scene's first sphere), wide enough for the perforation and its lip and a fraction
// of the ~8 D plates of SPEC §3; a plate with no projectile to size it is fine throughout.
inline double plate_fine_radius(const Scene& scene, const PartSpec& plate) {
  if (scene.mesh.fine_radius > 0) return scene.mesh.fine_radius;
  for (const PartSpec& p : scene.parts)
    if (p.shape == Shape::sphere) return p.diameter > 0 ? 1.5 * p.diameter : plate.radius;
  return plate.radius;
}

}  // namespace hvi
