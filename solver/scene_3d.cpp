#include "scene_3d.hpp"

#include <cmath>
#include <stdexcept>

#include "hex_mesher.hpp"
#include "part_mesh_rules.hpp"

namespace hvi {

namespace {
const PartSpec* projectile_of(const Scene& scene) {
  for (const PartSpec& p : scene.parts)
    if (p.shape == Shape::sphere) return &p;
  return nullptr;
}
}  // namespace

double time_of_impact_3d(const Scene& scene) {
  const PartSpec* p = projectile_of(scene);
  if (!p || !scene.time.relative_to_impact) return 0.0;
  return scene.projectile_gap / (std::abs(p->velocity_z) * std::cos(p->obliquity));
}

double full_body_factor_3d(const Scene& scene) {
  const PartSpec* p = projectile_of(scene);
  return p && p->obliquity != 0.0 ? 2.0 : 4.0;
}

Scene3 scene_3d(const Scene& scene) {
  Scene3 s3;
  s3.name = scene.name;
  s3.parts = scene.parts;
  s3.solver = scene.solver;
  s3.end_time = time_of_impact_3d(scene) + scene.time.end;
  s3.mesh_size = coarsest_plate_mesh_size(scene);
  const PartSpec* projectile = projectile_of(scene);
  const bool oblique = projectile && projectile->obliquity != 0.0;
  const Symmetry3 symmetry = oblique ? Symmetry3::half : Symmetry3::quarter;
  s3.constraints.push_back({1, 0.0, kFixY});
  if (!oblique) s3.constraints.push_back({0, 0.0, kFixX});
  const double sphere_size = sphere_mesh_size(scene.mesh);
  for (int k = 0; k < static_cast<int>(scene.parts.size()); ++k) {
    const PartSpec& p = scene.parts[k];
    const int first = s3.mesh.num_nodes();
    switch (p.shape) {
      case Shape::sphere: {
        if (p.velocity_r != 0.0)
          throw std::invalid_argument("part '" + p.name + "': a sphere's velocity is along the normal in 3D");
        add_ball(s3.mesh, k, p.diameter, p.center_z, sphere_size, symmetry);
        // Oblique: the sphere starts up its own flight path, so that it first touches the plate
        // at the origin, where the plate's mesh is finest: x0 = -(gap along the normal) tan(angle).
        const double x0 = -(p.center_z - 0.5 * p.diameter) * std::tan(p.obliquity);
        for (int n = first; n < s3.mesh.num_nodes(); ++n) s3.mesh.x[n] += x0;
        const double v = std::abs(p.velocity_z);
        s3.velocity.push_back({v * std::sin(p.obliquity), 0.0, -v * std::cos(p.obliquity)});
        break;
      }
      case Shape::plate: {
        add_plate_3d(s3.mesh, k, p.thickness, p.radius, p.front_z, plate_mesh_spec(scene.mesh, p),
                     plate_fine_radius(scene, p), symmetry);
        s3.velocity.push_back({0.0, 0.0, p.velocity_z});
        if (p.fix_outer_edge) {  // SPEC §1: the front-facing outer edge held in the impact direction
          const double tol = 1e-9 * std::max(p.radius, p.thickness);
          for (int n = first; n < s3.mesh.num_nodes(); ++n)
            if (std::hypot(s3.mesh.x[n], s3.mesh.y[n]) >= p.radius - tol && s3.mesh.z[n] >= p.front_z - tol)
              s3.node_constraints.push_back({n, kFixZ});
        }
        break;
      }
      case Shape::block: throw std::invalid_argument("part '" + p.name + "': blocks have no 3D mesh");
    }
  }
  return s3;
}

}  // namespace hvi
