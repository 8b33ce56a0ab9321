#pragma once
// Materials from JSON (SPEC §2): configs/materials/<name>.json, or the same schema inline in a
// scene. Units are named in the keys (yield_mpa, density_kg_m3); hvi::Material holds SI.
#include <nlohmann/json.hpp>
#include <string>

#include "config_error.hpp"
#include "data_dirs.hpp"
#include "material.hpp"

namespace hvi {

// The file of a named material, <config_dir>/materials/<name>.json resolved (config_file): the name
// must be a plain file stem, the file must exist and, after links, lie inside the configs folder.
// Errors name `field` and show the file as "materials/<name>.json", never an absolute path.
std::string material_path(const std::string& name, const std::string& field = "material");

// The JSON of a named material file (material_path, read by load_json_file); errors as above.
nlohmann::json material_document(const std::string& name, const std::string& field = "material");

// Validates one material object; error fields are below `field` ("projectile.material.poisson_ratio").
Material material_from_json(const nlohmann::json& object, const std::string& field);

// Loads a named material file; errors in its content name the field below `field` and the file.
Material load_material(const std::string& name, const std::string& field = "material");

// A part's "material": a name (string) or an inline object.
Material material_from_spec(const nlohmann::json& value, const std::string& field);

}  // namespace hvi
