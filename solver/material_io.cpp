#include "material_io.hpp"

#include <filesystem>
#include <optional>

#include "json_reader.hpp"

namespace hvi {

using nlohmann::json;

namespace {

// How messages show a material's file: relative to the configs folder, as the scene names it.
std::string shown_file(const std::string& name) { return "materials/" + name + ".json"; }

}  // namespace

std::string material_path(const std::string& name, const std::string& field) {
  if (!is_plain_name(name))
    throw ConfigError(field,
                      "material name must be a file stem: 1-100 letters, digits, '.', '_', '-' (got \"" + name + "\")");
  const std::optional<std::filesystem::path> file = config_file(shown_file(name), field);
  if (!file)
    throw ConfigError(field,
                      "unknown material \"" + name + "\" (no file " + shown_file(name) + " in the configs folder)");
  return file->string();
}

json material_document(const std::string& name, const std::string& field) {
  const std::string path = material_path(name, field);
  try {
    return load_json_file(path);
  } catch (const ConfigError& e) {
    throw ConfigError(field, shown_file(name) + ": " + e.reason);  // e.field is the absolute path
  }
}

Material material_from_json(const json& object, const std::string& field) {
  ObjectReader r(object, field);
  Material m;
  m.name = r.string("name", "inline");
  m.density = r.number("density_kg_m3", gt_le(0, 1e5));
  m.youngs_modulus = r.number("youngs_modulus_gpa", gt_le(0, 2000)) * 1e9;
  m.poisson_ratio = r.number("poisson_ratio", gt_lt(0, 0.5));  // 0.5 would make K infinite
  m.specific_heat = r.number("specific_heat_j_kgk", gt_le(0, 1e5));
  m.taylor_quinney = r.number("taylor_quinney", ge_le(0, 1));
  m.room_temperature = r.number("room_temperature_k", gt_le(0, 1e4));
  Range above_room = gt_le(m.room_temperature, 1e5);
  above_room.lo_label = "room_temperature_k";
  m.melting_temperature = r.number("melting_temperature_k", above_room);  // T* = (T-T0)/(Tm-T0) needs Tm > T0
  Range failure_window = gt_le(m.room_temperature, m.melting_temperature);
  failure_window.lo_label = "room_temperature_k";
  failure_window.hi_label = "melting_temperature_k";
  m.critical_temperature = r.number("critical_temperature_k", failure_window);
  m.thermal_expansion = r.number("thermal_expansion_1_k", ge_le(0, 1e-3));

  ObjectReader strength = r.object("strength");
  m.strength.yield_pa = strength.number("yield_mpa", gt_le(0, 1e5)) * 1e6;
  m.strength.q1_pa = strength.number("q1_mpa", ge_le(0, 1e5)) * 1e6;
  m.strength.c1 = strength.number("c1", ge_le(0, 1e6));
  m.strength.q2_pa = strength.number("q2_mpa", ge_le(0, 1e5)) * 1e6;
  m.strength.c2 = strength.number("c2", ge_le(0, 1e6));
  m.strength.rate_sensitivity = strength.number("rate_sensitivity_c", ge_le(0, 1));
  m.strength.reference_strain_rate = strength.number("reference_strain_rate_1_s", 1.0, gt_le(0, 1e12));
  m.strength.thermal_softening_m = strength.number("thermal_softening_m", gt_le(0, 100));
  strength.finish();

  ObjectReader failure = r.object("failure");
  m.cockcroft_latham_wc = failure.number("cockcroft_latham_wc_mpa", gt_le(0, 1e6)) * 1e6;
  m.spall_strength = failure.number("spall_strength_gpa", 0.0, ge_le(0, 1e3)) * 1e9;
  m.regularisation_length = failure.number("regularisation_length_mm", 0.0, ge_le(0, 100)) * 1e-3;
  failure.finish();

  ObjectReader eos = r.object("mie_gruneisen");
  m.mie_gruneisen.c0_m_s = eos.number("c0_m_s", gt_le(0, 1e5));
  m.mie_gruneisen.s = eos.number("s", ge_le(0, 10));
  m.mie_gruneisen.gamma0 = eos.number("gamma0", ge_le(0, 10));
  m.mie_gruneisen.a = eos.number("a", ge_le(0, 10));
  eos.finish();

  r.finish();
  return m;
}

Material load_material(const std::string& name, const std::string& field) {
  const json object = material_document(name, field);
  try {
    Material m = material_from_json(object, field);
    if (!object.contains("name")) m.name = name;
    return m;
  } catch (const ConfigError& e) {
    throw ConfigError(e.field, e.reason + " (in " + shown_file(name) + ")");
  }
}

Material material_from_spec(const json& value, const std::string& field) {
  if (value.is_string()) return load_material(value.get<std::string>(), field);
  if (value.is_object()) return material_from_json(value, field);
  throw ConfigError(field, "must be a material name or an inline material object (got " + brief(value) + ")");
}

}  // namespace hvi
