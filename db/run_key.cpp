#include "run_key.hpp"

#include <exception>

#include "input_hash.hpp"
#include "json_reader.hpp"
#include "material_io.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// Every "material" named by a string anywhere in the scene (projectile, target, bumper, rear wall,
// blocks), with its file's content. A name that is not a readable material file maps to null: the
// run then fails the same way every time, and its key still differs from a readable one's.
void collect_materials(const json& value, json& materials) {
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (key == "material" && item.is_string()) {
        const std::string name = item.get<std::string>();
        if (materials.contains(name)) continue;
        try {
          materials[name] = load_json_file(material_path(name));
        } catch (const std::exception&) {
          materials[name] = nullptr;
        }
      } else {
        collect_materials(item, materials);
      }
    }
  } else if (value.is_array()) {
    for (const json& item : value) collect_materials(item, materials);
  }
}

}  // namespace

json run_identity(const json& resolved_scene, const std::string& solver_build) {
  json materials = json::object();
  collect_materials(resolved_scene, materials);
  return {{"scene", resolved_scene}, {"materials", materials}, {"solver", solver_build}};
}

std::string run_key(const json& resolved_scene, const std::string& solver_build) {
  return input_hash(run_identity(resolved_scene, solver_build));
}

}  // namespace hvi
