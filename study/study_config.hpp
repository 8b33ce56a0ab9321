#pragma once
// Study documents (configs/studies/*.json; docs/studies.md): read strictly like scenes (unknown
// keys refused, every value checked, errors name the field). A document says which study it is
// with "study": "convergence" or "sweep"; a scene file has no "study" key, which is how the
// commands tell a study document from a scene given directly.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"

namespace hvi::study {

// True when the document is a study document (has a "study" key).
bool is_study_document(const nlohmann::json& document);

// An optional array of "key.path=value" strings (`key` absent: empty).
std::vector<std::string> read_assignments(ObjectReader& reader, const std::string& key);

// A file named by a study document under `key` ("scene", "campaign"): relative to the document's
// folder unless absolute. The file must exist; `what` names it in the error ("no such scene file").
std::string read_file_path(ObjectReader& reader, const std::string& key, const std::string& what,
                           const std::string& document_path);
inline std::string read_scene_path(ObjectReader& reader, const std::string& document_path) {
  return read_file_path(reader, "scene", "scene", document_path);
}

// The keys every study document starts with: "study" (must be `kind`; `what` names the kind in the
// error, e.g. "a sweep"), "name" (default: the file's stem; a plain name) and "description".
struct StudyHeader {
  std::string name, description;
};
StudyHeader read_study_header(ObjectReader& reader, const std::string& kind, const std::string& what,
                              const std::string& document_path);

}  // namespace hvi::study
