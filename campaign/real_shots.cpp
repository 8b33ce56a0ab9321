#include "real_shots.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "ballistic_limit_equations.hpp"
#include "config_error.hpp"
#include "json_reader.hpp"
#include "material_io.hpp"
#include "mesh_rule.hpp"

namespace hvi {
namespace {

using nlohmann::json;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double rounded(double x, double grid) { return std::round(x / grid) * grid; }

// Element layers through a real shot's bumper, at least (see real_shot_scene).
constexpr double min_bumper_elements = 3.0;

}  // namespace

std::vector<RealShot> load_real_shots(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cannot open the shots file");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path, "empty file");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  const char* const needed[] = {"source",   "shotID",       "proj_mat", "proj_density", "proj_diam",  "angle",
                                "velocity", "bumper_thick", "standoff", "wall_yield",   "wall_thick", "result"};
  for (const char* name : needed)
    if (!column.count(name)) throw ConfigError(path, std::string("missing column ") + name);
  std::getline(in, line);  // units
  std::vector<RealShot> shots;
  int line_no = 2;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no);
    auto text = [&](const char* name) -> std::string {
      const std::size_t i = column.at(name);
      if (i >= cells.size()) throw ConfigError(where, std::string("missing value of ") + name);
      return cells[i];
    };
    auto number = [&](const char* name) {
      const std::string t = text(name);
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(t, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != t.size() || !std::isfinite(x) || x < 0)
        throw ConfigError(where, std::string(name) + ": not a number >= 0 (got '" + t + "')");
      return x;
    };
    RealShot s;
    s.source = text("source");
    s.shot_id = text("shotID");
    s.projectile_material = text("proj_mat");
    s.projectile_density_g_cm3 = number("proj_density");
    s.diameter_mm = 10 * number("proj_diam");
    s.angle_deg = number("angle");
    s.velocity_km_s = number("velocity");
    s.bumper_thickness_mm = 10 * number("bumper_thick");
    s.standoff_mm = 10 * number("standoff");
    s.wall_yield_ksi = number("wall_yield");
    s.wall_thickness_mm = 10 * number("wall_thick");
    const std::string result = text("result");
    if (result != "P" && result != "NP") throw ConfigError(where, "result: must be P or NP (got '" + result + "')");
    s.perforated = result == "P";
    shots.push_back(s);
  }
  return shots;
}

json real_shot_scene(const json& whipple, const RealShot& shot) {
  json scene = whipple;
  scene["name"] = "shot_" + shot.source + "_" + shot.shot_id;
  scene["description"] =
      "Real shot " + shot.shot_id + " of " + shot.source + " (reference/whipple_experiments_dev.csv)";
  // The projectile: the scene's material model with the shot's density.
  const json& named = scene["projectile"]["material"];
  json material = named.is_string() ? material_document(named.get<std::string>(), "projectile.material") : named;
  material["name"] = shot.projectile_material + " (AA6061-T6 model, shot density)";
  material["density_kg_m3"] = shot.projectile_density_g_cm3 * 1000.0;
  scene["projectile"]["material"] = material;
  scene["projectile"]["diameter_mm"] = shot.diameter_mm;
  scene["projectile"]["velocity_km_s"] = shot.velocity_km_s;
  // An oblique shot (reference/whipple_oblique_dev.csv) is not axisymmetric: it runs in 3D (issue 15).
  if (shot.angle_deg > 0) {
    scene["projectile"]["obliquity_deg"] = shot.angle_deg;
    scene["formulation"] = "3d";
  }
  scene["bumper"]["thickness_mm"] = shot.bumper_thickness_mm;
  scene["rear_wall"]["thickness_mm"] = shot.wall_thickness_mm;
  scene["rear_wall"]["standoff_mm"] = shot.standoff_mm;
  // Mesh (mesh_rule.hpp): the scene's shield mesh (`--set mesh.size_mm=...`; default the campaigns'
  // default_shield_mesh_mm) for every shot, the projectile by the campaigns' default rule. A bumper
  // resolved by fewer than min_bumper_elements layers does not fragment the projectile the way a
  // real one does (its shock and release are not resolved), so a thinner bumper refines the whole
  // shield mesh of its shot once, from the bumper's thickness alone: shots of one bumper share one
  // shield mesh whatever the projectile's diameter.
  MeshRule mesh;
  mesh.shield_mesh_mm = scene["mesh"].value("size_mm", default_shield_mesh_mm);
  if (shot.bumper_thickness_mm > 0)
    mesh.shield_mesh_mm = std::min(mesh.shield_mesh_mm, shot.bumper_thickness_mm / min_bumper_elements);
  apply_mesh_rule(scene, mesh, shot.diameter_mm);
  const double after_us = scene["time"].value("end_us", 60.0);
  scene["time"]["end_us"] = rounded(shot.standoff_mm / (0.5 * shot.velocity_km_s) + after_us, 1e-3);
  scene["time"].erase("snapshots_us");
  scene["output"]["hdf5"] = false;
  scene["output"]["pictures"] = false;
  return scene;
}

bool empirical_predicts_failure(const RealShot& shot) {
  ble::WhippleShield s;
  s.bumper_thickness_cm = shot.bumper_thickness_mm / ble::mm_per_cm;
  s.bumper_density_g_cm3 = ble::aa6061_density_g_cm3;
  s.standoff_cm = shot.standoff_mm / ble::mm_per_cm;
  s.wall_thickness_cm = shot.wall_thickness_mm / ble::mm_per_cm;
  s.wall_yield_ksi = shot.wall_yield_ksi;
  ble::Impact impact;
  impact.velocity_km_s = shot.velocity_km_s;
  impact.angle_deg = shot.angle_deg;
  impact.projectile_density_g_cm3 = shot.projectile_density_g_cm3;
  const ble::CriticalDiameter dc = ble::whipple_critical_diameter(s, impact);
  return dc.valid && shot.diameter_mm >= dc.diameter_mm();
}

}  // namespace hvi
