#pragma once
// Real Whipple-shield shots (reference/whipple_experiments_dev.csv: Swift et al., AFML-TR-67-324
// and AFML-TR-68-257) as the test of the classification (SPEC §6): each shot becomes a scene —
// the project's Whipple scene with the shot's bumper, standoff, rear wall, projectile diameter,
// density and velocity — and its simulated outcome is compared with the experiment's.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hvi {

struct RealShot {
  std::string source, shot_id;
  std::string projectile_material;
  double projectile_density_g_cm3 = 0;
  double diameter_mm = 0, velocity_km_s = 0, angle_deg = 0;
  double bumper_thickness_mm = 0, standoff_mm = 0, wall_thickness_mm = 0, wall_yield_ksi = 0;
  bool perforated = false;  // the experiment's result: P (rear wall perforated) or NP
};

// Reads the CSV (header row, units row, one shot per row). A malformed file or row is a
// ConfigError naming the file, line and column.
std::vector<RealShot> load_real_shots(const std::string& path);

// The scene of one shot: `whipple` (the project's Whipple scene JSON) with the shot's geometry and
// impact. The projectile keeps the scene's AA6061-T6 model with the shot's density (the shots'
// AA2017-T4 has no model here: its density is the one property the equations use). Mesh
// (mesh_rule.hpp): the shield at the scene's mesh.size_mm, refined for the shot (from its bumper's
// thickness, never its diameter) only where the bumper would get fewer than 3 elements through its
// thickness; the projectile at min(shield mesh, d / 8). End time: as in a campaign,
// standoff / (0.5 V) plus the scene's end_us.
nlohmann::json real_shot_scene(const nlohmann::json& whipple, const RealShot& shot);

// The Christiansen prediction for the shot (ble.md, Whipple, with its own t_b, S, t_w, yield,
// densities): true when the equation says the rear wall fails.
bool empirical_predicts_failure(const RealShot& shot);

}  // namespace hvi
