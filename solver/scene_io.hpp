#pragma once
// Scenes from JSON (SPEC §3, §8; schema in docs/scene-format.md). The file speaks the user's units
// (mm, km/s, us); hvi::Scene holds SI. `--set` overrides edit the raw JSON before validation, so
// they go through exactly the same checks as the file.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "json_reader.hpp"  // load_json_file
#include "scene.hpp"

namespace hvi {

// Applies one "key.path=value" assignment. The path is dotted keys with "[i]" or ".i" for array
// elements ("blocks[0].cells", "time.snapshots_us.1"); missing objects on the way are created, so
// a misspelt key is then refused by validation as an unknown key. The value is JSON if it parses
// as JSON, else a string.
void apply_override(nlohmann::json& root, const std::string& assignment);

// Validates a scene object. `default_name` names a scene that has no "name".
Scene scene_from_json(const nlohmann::json& root, const std::string& default_name = "scene");

// The scene file's JSON with the overrides applied (not validated): what a run actually used.
nlohmann::json resolved_scene_json(const std::string& path, const std::vector<std::string>& overrides);

// load_json_file + overrides + scene_from_json; an unnamed scene takes its file's stem.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace hvi
