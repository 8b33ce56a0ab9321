#pragma once
// The mesh of a shield run (issue 12): the shield (bumper, rear wall or plate) has one element size
// for every run of a campaign, so that a bisection compares diameters on the same shield mesh and
// its bracket does not move with a mesh that changes between steps; only the projectile is meshed
// from its own diameter, so that a small projectile still spans enough elements. The scene carries
// both (mesh.size_mm for the plates, mesh.projectile_size_mm for the sphere: docs/scene-format.md).
#include <string>

#include <nlohmann/json.hpp>

namespace hvi {

// The published study's converged element size (SPEC §3: "about 0.25 mm"), the default shield mesh
// of campaigns and real shots. A convergence study of the critical diameter (docs/studies.md) is
// to confirm or change it; this is the one place it is written.
inline constexpr double default_shield_mesh_mm = 0.25;
// Projectile elements across its diameter: 8 keeps a 0.5 mm projectile at 16 elements over its
// axisymmetric half-section's height, and a 2 mm one at the shield's 0.25 mm.
inline constexpr double default_projectile_elements_per_diameter = 8.0;

struct MeshRule {
  double shield_mesh_mm = default_shield_mesh_mm;  // mesh.size_mm of every run
  // The projectile's element size is min(shield_mesh_mm, d / this); 0: the shield's.
  double projectile_elements_per_diameter = default_projectile_elements_per_diameter;
};

// The projectile's element size (mm) for a diameter, on the 1e-4 mm grid (never below one step).
double projectile_mesh_mm(const MeshRule& rule, double diameter_mm);

// Writes the rule into a scene: mesh.size_mm = the shield mesh, mesh.projectile_size_mm = the
// projectile's (explicitly, so a stored input says what ran), both on the 1e-4 mm grid so that the
// same request has the same run key.
void apply_mesh_rule(nlohmann::json& scene, const MeshRule& rule, double diameter_mm);

// The mesh check's rule (hvi campaign --mesh-check): the next finer shield mesh, h / 2, with the
// same projectile rule (so the projectile is refined with it where the shield mesh bounds it).
MeshRule finer_mesh(const MeshRule& rule);

// "min(0.25 mm, d / 8)", "0.25 mm (the shield mesh)": the projectile rule for a reader.
std::string projectile_rule_text(const MeshRule& rule);

}  // namespace hvi
