#include "text_limits.hpp"

#include "api_error.hpp"

namespace hvi::server {

void check_text_sizes(const nlohmann::json& document, const std::string& field) {
  if (document.is_string()) {
    const std::size_t size = document.get_ref<const std::string&>().size();
    if (size > max_text_bytes)
      throw ApiError(400, field.empty() ? "body" : field,
                     (field.empty() ? std::string("the document") : field) + ": text of " + std::to_string(size) +
                         " bytes, over the " + std::to_string(max_text_bytes) + "-byte limit");
  } else if (document.is_object()) {
    for (const auto& [key, value] : document.items()) {
      if (key.size() > max_key_bytes)
        throw ApiError(400, field.empty() ? "body" : field,
                       (field.empty() ? std::string("the document") : field) + ": a key of " +
                           std::to_string(key.size()) + " bytes, over the " + std::to_string(max_key_bytes) +
                           "-byte limit for a key");
      check_text_sizes(value, field.empty() ? key : field + "." + key);
    }
  } else if (document.is_array()) {
    for (std::size_t i = 0; i < document.size(); ++i)
      check_text_sizes(document[i], field + "[" + std::to_string(i) + "]");
  }
}

}  // namespace hvi::server
