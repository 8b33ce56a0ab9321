#include "scene_io.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "material_io.hpp"

namespace hvi {
namespace {

using nlohmann::json;

constexpr double mm = 1e-3;
constexpr double us = 1e-6;
constexpr double km_s = 1e3;
constexpr double mg = 1e-6;  // kg

// ---- --set overrides ------------------------------------------------------------------------

struct PathStep {
  std::string key;  // object key; for "[i]" steps the digits
  bool bracketed = false;  // written as "[i]": always an array index
};

bool all_digits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

std::vector<PathStep> parse_override_path(const std::string& path) {
  const auto bad = [&](const std::string& why) {
    return ConfigError("--set", "bad key path \"" + path + "\": " + why);
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) throw bad("empty key");
    steps.push_back({key, false});
    i = end == std::string::npos ? path.size() : end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw bad("missing ']'");
      const std::string index = path.substr(i + 1, close - i - 1);
      if (!all_digits(index) || index.size() > 9) throw bad("array index must be a small non-negative integer");
      steps.push_back({index, true});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') throw bad("expected '.' or '[' after ']'");
      if (++i == path.size()) throw bad("empty key");
    }
  }
  if (steps.empty()) throw bad("empty key");
  return steps;
}

// The value of "--set key=value": JSON when it parses (numbers, booleans, arrays, objects, quoted
// strings), else the raw text as a string (SPEC §8). JSON is read by the one document reader, so a
// value nested too deep or giving a key twice is refused, not taken. A number too large for a
// double ("1e999") fails to parse as JSON; it is refused here instead of quietly becoming a string.
json parse_override_value(const std::string& text, const std::string& field) {
  if (json::accept(text)) {  // accept() builds nothing, so any depth is safe here
    try {
      return parse_json_document(text);
    } catch (const ConfigError& e) {  // a duplicate key is named by its path below the --set key
      if (e.field.empty()) throw ConfigError(field, e.reason);
      throw ConfigError(e.field.front() == '[' ? field + e.field : child_path(field, e.field), e.reason);
    }
  }
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && !std::isfinite(x))
    throw ConfigError(field, "must be a finite number (got " + text + ")");
  return json(text);
}

std::string where(const std::string& path) { return path.empty() ? "(top level)" : path; }

// ---- scene validation -----------------------------------------------------------------------

void require_plain_name(const std::string& name, const std::string& field, const std::string& what) {
  if (!is_plain_name(name))
    throw ConfigError(field, what + " must be 1-100 letters, digits, '.', '_', '-' (got \"" + name + "\")");
}

// Material, equation of state and strength model: common to every kind of part.
void read_part_physics(ObjectReader& r, PartSpec& part) {
  const json& material = r.require("material");
  part.material = material_from_spec(material, r.field("material"));
  part.material_name = material.is_string() ? material.get<std::string>() : part.material.name;
  part.eos = r.choice("eos", "mie_gruneisen", {"mie_gruneisen", "linear"}) == "linear" ? EosKind::linear
                                                                                       : EosKind::mie_gruneisen;
  part.strength =
      r.choice("strength", "mjc", {"mjc", "elastic"}) == "elastic" ? StrengthKind::elastic : StrengthKind::mjc;
}

// The sphere starts `gap` above the plate's front face (z = 0) and flies in -z (SPEC §3).
PartSpec read_projectile(ObjectReader r, double& gap) {
  PartSpec p;
  p.name = "projectile";
  p.shape = Shape::sphere;
  read_part_physics(r, p);
  p.diameter = r.number("diameter_mm", gt_le(0, 100)) * mm;
  p.velocity_z = -r.number("velocity_km_s", gt_le(0, 30)) * km_s;
  // degrees from the plate normal, in the x-z plane (3D only; SPEC §3)
  p.obliquity = r.number("obliquity_deg", 0.0, ge_le(0, 80)) * std::numbers::pi / 180.0;
  gap = r.number("gap_mm", gap / mm, gt_le(0, 100)) * mm;
  p.center_z = gap + 0.5 * p.diameter;
  r.finish();
  return p;
}

// A plate: the target of a single-plate scene, or a Whipple shield's bumper or rear wall. Plates
// are stacked along -z: the first one's front face is at z = 0.
PartSpec read_plate(ObjectReader r, const std::string& name, double front_z, double* standoff) {
  PartSpec p;
  p.name = name;
  p.shape = Shape::plate;
  read_part_physics(r, p);
  p.thickness = r.number("thickness_mm", gt_le(0, 500)) * mm;
  p.radius = r.number("radius_mm", gt_le(0, 2000)) * mm;
  if (standoff) *standoff = r.number("standoff_mm", gt_le(0, 2000)) * mm;
  p.front_z = front_z - (standoff ? *standoff : 0.0);
  p.fix_outer_edge = r.boolean("fix_outer_edge", true);  // SPEC §1 boundary condition
  p.mesh_size = r.number("mesh_size_mm", 0.0, ge_le(0, 50)) * mm;
  r.finish();
  return p;
}

// A uniform r-z block, for verification scenes (wave speed, Hugoniot, ...).
PartSpec read_block(ObjectReader r) {
  PartSpec p;
  p.shape = Shape::block;
  p.name = r.string("name");
  require_plain_name(p.name, r.field("name"), "a block name");
  if (p.name == "projectile" || p.name == "target" || p.name == "bumper" || p.name == "rear_wall")
    throw ConfigError(r.field("name"), "\"" + p.name + "\" is reserved for the scene's own " + p.name);
  read_part_physics(r, p);

  const std::vector<double> rr = r.numbers("r_mm", 2, ge_le(0, 2000));
  if (!(rr[0] < rr[1])) throw ConfigError(r.field("r_mm"), "must be [r_min, r_max] with r_min < r_max");
  const std::vector<double> zz = r.numbers("z_mm", 2, ge_le(-2000, 2000));
  if (!(zz[0] < zz[1])) throw ConfigError(r.field("z_mm"), "must be [z_min, z_max] with z_min < z_max");
  p.r_min = rr[0] * mm, p.r_max = rr[1] * mm, p.z_min = zz[0] * mm, p.z_max = zz[1] * mm;

  const std::vector<long> cells = r.integers("cells", 2, 1, 100000);
  if (cells[0] * cells[1] > 50'000'000) throw ConfigError(r.field("cells"), "must give at most 5e7 cells");
  p.cells_r = static_cast<int>(cells[0]), p.cells_z = static_cast<int>(cells[1]);

  const std::vector<double> v = r.numbers("velocity_m_s", {0, 0}, 2, ge_le(-30000, 30000));
  p.velocity_r = v[0], p.velocity_z = v[1];
  p.confine_radial = r.boolean("confine_radial", false);
  r.finish();
  return p;
}

MeshSpec read_mesh(ObjectReader r) {
  MeshSpec m;
  m.size = r.number("size_mm", m.size / mm, gt_le(0, 50)) * mm;
  m.projectile_size = r.number("projectile_size_mm", m.projectile_size / mm, ge_le(0, 50)) * mm;
  m.fine_radius = r.number("fine_radius_mm", m.fine_radius / mm, ge_le(0, 2000)) * mm;
  m.growth = r.number("growth", m.growth, ge_le(1, 2));
  Range coarser = ge_le(m.size / mm, 100);
  coarser.lo_label = "size_mm";
  m.max_size = r.number("max_size_mm", std::max(m.max_size, m.size) / mm, coarser) * mm;
  r.finish();
  return m;
}

SolverSpec read_solver(ObjectReader r, Formulation formulation) {
  SolverSpec s;
  s.cfl_safety = r.number("cfl_safety", s.cfl_safety, gt_le(0, 0.9));  // SPEC §1: f <= 0.9
  s.bulk_viscosity_quadratic = r.number("bulk_viscosity_quadratic", s.bulk_viscosity_quadratic, ge_le(0, 10));
  s.bulk_viscosity_linear = r.number("bulk_viscosity_linear", s.bulk_viscosity_linear, ge_le(0, 10));
  s.hourglass_coefficient = r.number("hourglass_coefficient", s.hourglass_coefficient, ge_le(0, 1));
  s.contact_penalty = r.number("contact_penalty", s.contact_penalty, gt_le(0, 4));
  s.contact_damping = r.number("contact_damping", s.contact_damping, ge_le(0, 1));
  s.contact_closing_fraction = r.number("contact_closing_fraction", s.contact_closing_fraction, gt_le(0, 1));
  s.contact_carry_angle_deg = r.number("contact_carry_angle_deg", s.contact_carry_angle_deg, ge_le(0, 60));
  s.failure = r.boolean("failure", s.failure);
  s.friction = r.number("friction", s.friction, ge_le(0, 1));
  s.particle_damping = r.number("particle_damping", s.particle_damping, ge_le(0, 1));
  s.particle_penalty = r.number("particle_penalty", s.particle_penalty, gt_le(0, 2));
  s.particles_per_element = static_cast<int>(r.integer("particles_per_element", s.particles_per_element, 1, 9));
  if (s.particles_per_element != 1 && s.particles_per_element != 4 && s.particles_per_element != 9)
    throw ConfigError(r.field("particles_per_element"), "must be 1, 4 or 9 (n x n particles per element; got " +
                                                            std::to_string(s.particles_per_element) + ")");
  // The default debris (docs/results/default_particle_kind.md): SPH where it exists, the
  // axisymmetric path; the 3D formulation has DES spheres only.
  const char* kind_default = formulation == Formulation::axisymmetric ? "sph" : "des";
  s.particle_kind =
      r.choice("particle_kind", kind_default, {"des", "sph"}) == "sph" ? ParticleKind::sph : ParticleKind::des;
  s.sph_shear_limiter = r.boolean("sph_shear_limiter", s.sph_shear_limiter);
  const char* molten_default = s.particle_kind == ParticleKind::des ? "released" : "at_criterion";
  s.molten_conversion = r.choice("molten_conversion", molten_default, {"released", "at_criterion"}) == "released"
                            ? MoltenConversion::released
                            : MoltenConversion::at_criterion;
  s.face_load_split =
      r.choice("face_load_split", "shape", {"shape", "mass"}) == "mass" ? FaceLoadSplit::mass : FaceLoadSplit::shape;
  s.energy_error_limit = r.number("energy_error_limit", s.energy_error_limit, gt_le(0, 1));
  s.erosion_dt_ratio = r.number("erosion_dt_ratio", s.erosion_dt_ratio, ge_le(0, 0.5));
  s.dt_collapse_ratio = r.number("dt_collapse_ratio", s.dt_collapse_ratio, gt_lt(0, 1));
  s.dormant_parts = r.boolean("dormant_parts", s.dormant_parts);
  s.max_steps = r.integer("max_steps", s.max_steps, 1, 1'000'000'000'000L);
  r.finish();
  return s;
}

// `run_start_us` is when the run starts on the scene's clock: 0, or -gap/V before first contact.
TimeSpec read_time(ObjectReader r, bool can_impact, double run_start_us) {
  TimeSpec t;
  const std::string relative_to = r.choice("relative_to", can_impact ? "impact" : "start", {"impact", "start"});
  if (relative_to == "impact" && !can_impact)
    throw ConfigError(r.field("relative_to"), "\"impact\" needs both a projectile and a target (use \"start\")");
  t.relative_to_impact = relative_to == "impact";
  if (!t.relative_to_impact) run_start_us = 0;

  const double end_us = r.number("end_us", t.end / us, gt_le(0, 1e5));
  t.end = end_us * us;
  Range within_run = ge_le(run_start_us, end_us);
  within_run.lo_label = t.relative_to_impact ? "the run start, gap/V before impact" : "";
  within_run.hi_label = "end_us";
  const std::vector<double> snapshots = r.numbers("snapshots_us", {}, 0, within_run);
  for (std::size_t i = 1; i < snapshots.size(); ++i)
    if (!(snapshots[i] > snapshots[i - 1]))
      throw ConfigError(element_path(r.field("snapshots_us"), i), "snapshot times must increase");
  for (double s : snapshots) t.snapshots.push_back(s * us);
  Range up_to_end = gt_le(0, end_us);
  up_to_end.hi_label = "end_us";
  t.history_interval = r.number("history_interval_us", t.history_interval / us, up_to_end) * us;
  r.finish();
  return t;
}

// The verdict's former thresholds, counted in elements or relative to the projectile, replaced by
// physical ones that are the same on every mesh and every shot (SPEC §5): a scene still giving one
// is refused with its replacement named, rather than as a mere unknown key.
void refuse_retired_classify_keys(const ObjectReader& c) {
  static const struct {
    const char* key;
    const char* replacement;
  } retired[] = {
      {"min_hole_radius_elements", "classify.min_hole_diameter_mm (a through-hole's diameter in mm, default 0.5)"},
      {"min_spall_mass_fraction", "classify.min_spall_mass_mg (a detached piece's mass in mg, default 1)"},
      {"min_spall_pieces", "classify.min_spall_mass_mg (one detached piece of at least 1 mg is spall)"},
  };
  for (const auto& r : retired)
    if (c.has(r.key))
      throw ConfigError(c.field(r.key), std::string("is no longer read; replaced by ") + r.replacement +
                                            ", the same on every mesh (docs/measurements.md)");
}

}  // namespace

void apply_override(json& root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw ConfigError("--set", "expected key.path=value (got \"" + assignment + "\")");
  const std::string path = assignment.substr(0, eq);
  const std::vector<PathStep> steps = parse_override_path(path);

  json* node = &root;
  std::string at;  // the path walked so far, for messages
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PathStep& step = steps[i];
    const bool last = i + 1 == steps.size();
    if (step.bracketed || (node->is_array() && all_digits(step.key) && step.key.size() <= 9)) {
      if (!node->is_array()) throw ConfigError(where(at), "is not an array (cannot index [" + step.key + "])");
      const std::size_t index = std::stoul(step.key);
      if (index >= node->size())
        throw ConfigError(element_path(at, index),
                          "index out of range (the array has " + std::to_string(node->size()) + " elements)");
      node = &(*node)[index];
      at = element_path(at, index);
      continue;
    }
    if (node->is_string() && i > 0 && steps[i - 1].key == "material" && !steps[i - 1].bracketed) {
      // A material given by name, and an override reaching into it ("--set
      // projectile.material.failure.cockcroft_latham_wc_mpa=139"): the part gets an inline copy of
      // the named file, which the override then edits. The file itself is untouched, and the other
      // parts naming it keep it.
      const std::string name = node->get<std::string>();
      *node = material_document(name, at);
      if (!node->is_object()) throw ConfigError(at, "materials/" + name + ".json: a material file holds one object");
      (*node)["name"] = name + " (edited)";  // what runs, pictures and stored inputs show
    }
    if (!node->is_object())
      throw ConfigError(where(at),
                        std::string("is a ") + node->type_name() + ", not an object (cannot set \"" + step.key + "\")");
    at = child_path(at, step.key);
    if (!node->contains(step.key) && !last) {
      // Creating the missing object lets "--set solver.cfl_safety=0.5" work on a file without a
      // "solver" section; a misspelt key is then refused by validation as unknown.
      if (steps[i + 1].bracketed) throw ConfigError(at, "no such array");
      (*node)[step.key] = json::object();
    }
    node = &(*node)[step.key];
  }
  *node = parse_override_value(assignment.substr(eq + 1), at);
}

Scene scene_from_json(const json& root, const std::string& default_name) {
  ObjectReader r(root, "");
  Scene scene;
  scene.name = r.string("name", default_name);
  require_plain_name(scene.name, "name", "a scene name (it names the output directory)");
  r.string("description", "");  // for people; the solver ignores it

  const std::string formulation = r.choice("formulation", "auto", {"auto", "axisymmetric", "3d"});

  const bool has_projectile = r.has("projectile");
  const bool has_bumper = r.has("bumper"), has_rear_wall = r.has("rear_wall");
  if (has_bumper != has_rear_wall)
    throw ConfigError(has_bumper ? "rear_wall" : "bumper", "a Whipple shield needs both bumper and rear_wall");
  if (has_bumper && r.has("target"))
    throw ConfigError("target", "a scene has either a target or a bumper and rear_wall, not both");
  const bool has_target = r.has("target") || has_bumper;
  if (has_projectile) scene.parts.push_back(read_projectile(r.object("projectile"), scene.projectile_gap));
  if (r.has("target")) scene.parts.push_back(read_plate(r.object("target"), "target", 0.0, nullptr));
  if (has_bumper) {
    scene.parts.push_back(read_plate(r.object("bumper"), "bumper", 0.0, nullptr));
    // The standoff is the gap between the bumper's rear face and the rear wall's front face.
    double standoff = 0;
    const double bumper_rear = -scene.parts.back().thickness;
    scene.parts.push_back(read_plate(r.object("rear_wall"), "rear_wall", bumper_rear, &standoff));
  }
  if (const json* blocks = r.find("blocks")) {
    if (!blocks->is_array())
      throw ConfigError("blocks", "must be an array of block objects (got " + brief(*blocks) + ")");
    for (std::size_t i = 0; i < blocks->size(); ++i) {
      PartSpec block = read_block(ObjectReader((*blocks)[i], element_path("blocks", i)));
      for (const PartSpec& other : scene.parts)
        if (other.name == block.name)
          throw ConfigError(element_path("blocks", i) + ".name", "\"" + block.name + "\" is used twice");
      scene.parts.push_back(std::move(block));
    }
  }
  if (scene.parts.empty())
    throw ConfigError("(top level)", "a scene needs at least one part: projectile, target or blocks");
  // SPEC §1: axisymmetric whenever the scene is (a normal impact), 3D otherwise, or as asked.
  const bool oblique = has_projectile && scene.parts.front().obliquity != 0.0;
  scene.formulation =
      formulation == "3d" || (formulation == "auto" && oblique) ? Formulation::three_d : Formulation::axisymmetric;
  if (oblique && scene.formulation == Formulation::axisymmetric)
    throw ConfigError("projectile.obliquity_deg",
                      "an oblique impact is not axisymmetric: it needs \"formulation\": "
                      "\"3d\" (or \"auto\")");
  if (scene.formulation == Formulation::three_d)
    for (std::size_t i = 0; i < scene.parts.size(); ++i)
      if (scene.parts[i].shape == Shape::block)
        throw ConfigError("formulation", "\"3d\" meshes spheres and plates; part '" + scene.parts[i].name +
                                             "' is a block (blocks are axisymmetric only)");

  scene.mesh = read_mesh(r.section("mesh"));
  scene.solver = read_solver(r.section("solver"), scene.formulation);
  if (scene.formulation == Formulation::three_d) {
    // Axisymmetric-only choices are refused rather than ignored by the 3D path.
    if (scene.solver.particle_kind == ParticleKind::sph)
      throw ConfigError("solver.particle_kind",
                        "\"sph\" debris is axisymmetric only; the 3D formulation has DES spheres");
    if (scene.solver.face_load_split == FaceLoadSplit::mass)
      throw ConfigError("solver.face_load_split", "\"mass\" is axisymmetric only");
    if (scene.solver.contact_carry_angle_deg > 0.0)
      throw ConfigError("solver.contact_carry_angle_deg", "is axisymmetric only");
  }
  const bool can_impact = has_projectile && has_target;
  // the sphere closes the gap along the plate normal at its normal speed
  const double run_start_us =
      can_impact ? -scene.projectile_gap /
                       (std::abs(scene.parts.front().velocity_z) * std::cos(scene.parts.front().obliquity)) / us
                 : 0.0;
  scene.time = read_time(r.section("time"), can_impact, run_start_us);

  // Outcome classification (SPEC §5): on for shields (a rear wall) unless switched off; a
  // single-plate scene asks for it with "classify": {"enabled": true} (a monolithic shield).
  {
    ObjectReader c = r.section("classify");
    scene.classify.enabled = c.boolean("enabled", has_bumper);
    if (scene.classify.enabled && !(has_projectile && has_target))
      throw ConfigError("classify.enabled", "outcome classification needs a projectile and a target or rear_wall");
    scene.classify.wall = has_bumper ? "rear_wall" : "target";
    scene.classify.stop_when_decided = c.boolean("stop_when_decided", true);
    scene.classify.check_interval =
        c.number("check_interval_us", scene.classify.check_interval / us, gt_le(0.01, 100)) * us;
    scene.classify.settled_fraction = c.number("settled_fraction", scene.classify.settled_fraction, gt_le(0, 0.5));
    scene.classify.min_hole_diameter =
        c.number("min_hole_diameter_mm", scene.classify.min_hole_diameter / mm, gt_le(0, 1000)) * mm;
    scene.classify.min_through_opening =
        c.number("min_through_opening_mm", scene.classify.min_through_opening / mm, ge_le(0, 1000)) * mm;
    scene.classify.min_spall_mass =
        c.number("min_spall_mass_mg", scene.classify.min_spall_mass / mg, gt_le(0, 1e6)) * mg;
    scene.classify.spall_gap = c.number("spall_gap_mm", scene.classify.spall_gap / mm, gt_le(0, 1000)) * mm;
    refuse_retired_classify_keys(c);
    scene.classify.spall_needs_fracture = c.boolean("spall_needs_fracture", scene.classify.spall_needs_fracture);
    c.finish();
  }

  ObjectReader output = r.section("output");
  scene.output.hdf5 = output.boolean("hdf5", scene.output.hdf5);
  scene.output.pictures = output.boolean("pictures", scene.output.pictures);
  output.finish();

  r.finish();
  return scene;
}

json resolved_scene_json(const std::string& path, const std::vector<std::string>& overrides) {
  json root = load_json_file(path);
  for (const std::string& assignment : overrides) apply_override(root, assignment);
  return root;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  Scene scene = scene_from_json(resolved_scene_json(path, overrides), std::filesystem::path(path).stem().string());
  scene.source_path = path;
  return scene;
}

}  // namespace hvi
