#include "campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "ballistic_limit_equations.hpp"
#include "json_reader.hpp"
#include "scene_io.hpp"

namespace hvi {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Velocities SPEC §3 covers and a margin for stability studies; diameters SPEC §3's range, wide.
const Range velocity_range = gt_le(0.0, 30.0);
const Range diameter_range = gt_le(0.0, 100.0);

std::vector<double> default_velocities() {
  std::vector<double> v;
  for (int i = 1; i <= 14; ++i) v.push_back(i);
  return v;
}

// Diameters go into the scene on the bisection's 1e-4 mm grid; writing them rounded keeps the
// resolved input (and so its hash) identical for the same request.
double on_grid(double x, double grid) { return std::round(x / grid) * grid; }

// A shield named by path: looked up from the working directory, then beside the campaign file;
// read, and named after its file when it has no name.
json load_shield(const std::string& text, const std::string& base_dir) {
  fs::path path = text;
  if (path.is_relative() && !base_dir.empty() && !fs::exists(path)) path = fs::path(base_dir) / path;
  if (!fs::exists(path)) throw ConfigError("shield", "scene file not found: " + text);
  json shield = load_json_file(path.string());
  if (!shield.contains("name")) shield["name"] = fs::path(text).stem().string();
  return shield;
}

// The shield mesh a campaign without shield_mesh_mm uses: the shield scene's own mesh.size_mm,
// else the default (mesh_rule.hpp). A size that is not a number is refused here, by its field,
// since every run overwrites it.
double shield_scene_mesh_mm(const json& shield) {
  const json mesh = shield.value("mesh", json::object());
  if (!mesh.is_object()) throw ConfigError("shield.mesh", "must be an object (got " + brief(mesh) + ")");
  if (!mesh.contains("size_mm")) return default_shield_mesh_mm;
  const json& size = mesh["size_mm"];
  if (!size.is_number() || !(size.get<double>() > 0 && size.get<double>() <= 50))
    throw ConfigError("shield.mesh.size_mm", "must be a number > 0 and <= 50 (got " + brief(size) + ")");
  return size.get<double>();
}

std::string format_km_s(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// Every run the campaign can make must be a valid scene, refused now, naming its field, rather
// than as runs in error once the campaign is under way. The rules give each velocity its own end
// time and each diameter its own projectile mesh, so every velocity is checked at both bracket
// ends (and at the finer mesh of the mesh check). The first velocity's problems that are not the
// rules' are the shield's own ("shield.<field>"); what fails only at some velocity, or the end
// time the end-time rule sets, names that velocity. The shield's classification must be on, or
// no run has an outcome.
void refuse_invalid_runs(const CampaignSpec& spec) {
  const std::string scene_name = spec.shield.value("name", spec.name);
  std::vector<MeshRule> meshes = {spec.mesh_rule};
  if (spec.mesh_check) meshes.push_back(finer_mesh(spec.mesh_rule));
  for (std::size_t i = 0; i < spec.velocities_km_s.size(); ++i) {
    const double v = spec.velocities_km_s[i];
    for (const MeshRule& mesh : meshes) {
      for (const double d : {spec.d_lo_mm, spec.d_hi_mm}) {
        try {
          const Scene scene = scene_from_json(campaign_run_scene(spec, v, d, mesh), scene_name);
          if (!scene.classify.enabled) throw ConfigError("classify.enabled", "must be true for a campaign shield");
        } catch (const ConfigError& e) {
          if (i == 0 && e.field != "time.end_us")
            throw ConfigError(e.field.empty() ? "shield" : "shield." + e.field, e.reason);
          const char* rule = e.field == "time.end_us"
                                 ? " (set by the end-time rule: standoff / (transit_speed_fraction V) + end_us)"
                                 : "";
          throw ConfigError(
              element_path("velocities_km_s", i),
              "at " + format_km_s(v) + " km/s its runs would be refused: shield." + e.field + rule + " " + e.reason);
        }
      }
    }
  }
}

}  // namespace

json CampaignSpec::to_json() const {
  json doc{{"name", name},
           {"shield", shield},
           {"velocities_km_s", velocities_km_s},
           {"diameter_bracket_mm", {d_lo_mm, d_hi_mm}},
           {"tolerance_mm", tolerance_mm},
           {"shield_mesh_mm", mesh_rule.shield_mesh_mm},
           {"projectile_elements_per_diameter", mesh_rule.projectile_elements_per_diameter},
           {"mesh_check", mesh_check},
           {"transit_speed_fraction", transit_speed_fraction}};
  if (transition_scan) doc["transition_scan"] = hvi::to_json(*transition_scan);
  return doc;
}

CampaignSpec campaign_from_json(const json& doc, const std::string& base_dir, const std::string& default_name) {
  if (!doc.is_object()) throw ConfigError("campaign", "must be a JSON object (got " + brief(doc) + ")");
  ObjectReader r(doc, "");
  CampaignSpec spec;
  spec.name = r.string("name", default_name);
  if (!is_plain_name(spec.name))
    throw ConfigError("name",
                      "must be 1-100 letters, digits, '.', '_' or '-' (got " + brief(doc.value("name", json())) + ")");
  r.string("description", "");

  const json& shield = r.require("shield");
  if (shield.is_string()) {
    spec.shield = load_shield(shield.get<std::string>(), base_dir);
  } else if (shield.is_object()) {
    spec.shield = shield;
    if (!spec.shield.contains("name")) spec.shield["name"] = spec.name;
  } else {
    throw ConfigError("shield", "must be a scene file path or a scene object (got " + brief(shield) + ")");
  }

  spec.velocities_km_s = r.numbers("velocities_km_s", default_velocities(), 0, velocity_range);
  if (spec.velocities_km_s.empty()) throw ConfigError("velocities_km_s", "must list at least one velocity");
  if (spec.velocities_km_s.size() > 100) throw ConfigError("velocities_km_s", "at most 100 velocities");
  {
    std::vector<double> sorted = spec.velocities_km_s;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw ConfigError("velocities_km_s", "lists a velocity twice");
  }
  const std::vector<double> bracket = r.numbers("diameter_bracket_mm", {0.5, 10.0}, 2, diameter_range);
  spec.d_lo_mm = bracket[0];
  spec.d_hi_mm = bracket[1];
  if (!(spec.d_hi_mm > spec.d_lo_mm)) throw ConfigError("diameter_bracket_mm", "must be [low, high] with high > low");
  spec.tolerance_mm = r.number("tolerance_mm", 0.1, gt_le(0.0, 100.0));
  if (!(spec.tolerance_mm >= 1e-3 && spec.tolerance_mm < spec.d_hi_mm - spec.d_lo_mm))
    throw ConfigError("tolerance_mm", "must be >= 0.001 and below the bracket's width");
  // The old rule refined the whole scene, shield included, for small projectiles; its key is
  // refused by name rather than read with another meaning.
  if (doc.contains("min_elements_per_diameter"))
    throw ConfigError("min_elements_per_diameter",
                      "replaced by projectile_elements_per_diameter (it refines the projectile only; the shield "
                      "keeps shield_mesh_mm for every run)");
  spec.mesh_rule.shield_mesh_mm = r.number("shield_mesh_mm", shield_scene_mesh_mm(spec.shield), gt_le(0.0, 50.0));
  spec.mesh_rule.projectile_elements_per_diameter =
      r.number("projectile_elements_per_diameter", default_projectile_elements_per_diameter, ge_le(0.0, 100.0));
  spec.mesh_check = r.boolean("mesh_check", false);
  spec.transition_scan = transition_scan_from_json(r.find("transition_scan"));
  spec.transit_speed_fraction = r.number("transit_speed_fraction", 0.5, gt_le(0.0, 1.0));
  r.finish();

  refuse_invalid_runs(spec);
  return spec;
}

CampaignSpec load_campaign(const std::string& path, const std::vector<std::string>& overrides) {
  json doc = load_json_file(path);
  const std::string base_dir = fs::path(path).parent_path().string();
  // "shield.x=..." edits the shield scene, so a shield given by path is read in first.
  std::vector<std::string> shield_overrides;
  for (const std::string& assignment : overrides) {
    if (assignment.rfind("shield.", 0) == 0) shield_overrides.push_back(assignment);
    else apply_override(doc, assignment);
  }
  if (!shield_overrides.empty() && doc.is_object() && doc.contains("shield") && doc["shield"].is_string()) {
    doc["shield"] = load_shield(doc["shield"].get<std::string>(), base_dir);
  }
  for (const std::string& assignment : shield_overrides) apply_override(doc, assignment);
  return campaign_from_json(doc, base_dir, fs::path(path).stem().string());
}

json campaign_run_scene(const CampaignSpec& spec, double velocity_km_s, double diameter_mm) {
  return campaign_run_scene(spec, velocity_km_s, diameter_mm, spec.mesh_rule);
}

json campaign_run_scene(const CampaignSpec& spec, double velocity_km_s, double diameter_mm, const MeshRule& mesh) {
  json scene = spec.shield;
  const double d = on_grid(diameter_mm, 1e-4);
  scene["projectile"]["diameter_mm"] = d;
  scene["projectile"]["velocity_km_s"] = velocity_km_s;
  // Mesh rule: the campaign's one shield mesh, the projectile's from its diameter.
  apply_mesh_rule(scene, mesh, d);
  // End-time rule: a Whipple's debris needs standoff / (f V) to reach the rear wall; the shield's
  // end_us is counted from then. The early stop (classify) ends most runs long before.
  if (scene.contains("rear_wall") && scene["rear_wall"].contains("standoff_mm") &&
      scene["rear_wall"]["standoff_mm"].is_number()) {
    const double transit_us =
        scene["rear_wall"]["standoff_mm"].get<double>() / (spec.transit_speed_fraction * velocity_km_s);
    const double after_us =
        scene.contains("time") && scene["time"].contains("end_us") && scene["time"]["end_us"].is_number()
            ? scene["time"]["end_us"].get<double>()
            : 60.0;
    scene["time"]["end_us"] = on_grid(transit_us + after_us, 1e-3);
  }
  // Campaign runs keep no field output: the store holds their results (pictures on request only).
  scene["output"]["hdf5"] = false;
  scene["output"]["pictures"] = false;
  if (scene.contains("time")) scene["time"].erase("snapshots_us");
  return scene;
}

double empirical_critical_diameter_mm(const json& shield, double velocity_km_s, std::string* note) {
  auto say = [&](const std::string& s) {
    if (note) *note = s;
  };
  say("");
  auto material_of = [](const json& part) {
    return part.value("material", json()).is_string() ? part["material"].get<std::string>() : "";
  };
  const json projectile = shield.value("projectile", json::object());
  const bool whipple = shield.contains("rear_wall") && shield.contains("bumper");
  const json wall = whipple ? shield["rear_wall"] : shield.value("target", json::object());
  // The equations are fitted to aluminium; this project's constants are AA6061-T6's (ble.md).
  for (const json* part : {&projectile, &wall}) {
    if (material_of(*part) != "aa6061-t6") {
      say("empirical curve only for AA6061-T6 shields and projectiles");
      return std::nan("");
    }
  }
  if (whipple && material_of(shield["bumper"]) != "aa6061-t6") {
    say("empirical curve only for AA6061-T6 shields and projectiles");
    return std::nan("");
  }
  ble::Impact impact = ble::aluminium_sphere(velocity_km_s);
  impact.angle_deg = projectile.value("obliquity_deg", 0.0);  // the equations' obliquity form (ble.md)
  ble::CriticalDiameter dc;
  if (whipple) {
    ble::WhippleShield s = ble::project_whipple();
    s.bumper_thickness_cm = shield["bumper"].value("thickness_mm", 0.0) / ble::mm_per_cm;
    s.wall_thickness_cm = wall.value("thickness_mm", 0.0) / ble::mm_per_cm;
    s.standoff_cm = wall.value("standoff_mm", 0.0) / ble::mm_per_cm;
    dc = ble::whipple_critical_diameter(s, impact);
  } else {
    ble::SingleWall s = ble::project_monolithic();
    s.thickness_cm = wall.value("thickness_mm", 0.0) / ble::mm_per_cm;
    dc = ble::single_wall_critical_diameter(s, impact);
  }
  say(dc.note);
  return dc.valid ? dc.diameter_mm() : std::nan("");
}

}  // namespace hvi
