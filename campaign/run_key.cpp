#include "run_key.hpp"

#include <exception>

#include "input_hash.hpp"
#include "json_reader.hpp"
#include "material_io.hpp"
#include "solver_build.hpp"

namespace hvi {
namespace {

using nlohmann::json;

void inline_materials(json& value) {
  if (value.is_object()) {
    for (auto& [key, item] : value.items()) {
      if (key == "material" && item.is_string()) {
        const std::string name = item.get<std::string>();
        try {
          json material = material_document(name);
          if (!material.is_object()) continue;  // refused by validation, by name, as before
          if (!material.contains("name")) material["name"] = name;
          item = std::move(material);
        } catch (const std::exception&) {
          // Not a readable material file: left as the name (see the header).
        }
      } else {
        inline_materials(item);
      }
    }
  } else if (value.is_array()) {
    for (json& item : value) inline_materials(item);
  }
}

}  // namespace

json self_contained_scene(const json& resolved_scene) {
  json scene = resolved_scene;
  inline_materials(scene);
  return scene;
}

std::string run_key(const json& self_contained, const std::string& solver_build) {
  return input_hash({{"scene", self_contained}, {"solver", solver_build}});
}

RunDefinition define_run(const json& resolved_scene) {
  RunDefinition run;
  run.scene = self_contained_scene(resolved_scene);
  run.key = run_key(run.scene, solver_build());
  return run;
}

}  // namespace hvi
