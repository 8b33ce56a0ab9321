#include "data_dirs.hpp"

#include <cstdlib>

#include "config_error.hpp"

namespace hvi {

namespace fs = std::filesystem;

std::string config_dir() {
  if (const char* dir = std::getenv("HVI_CONFIG_DIR"); dir && *dir) return dir;
  return HVI_CONFIG_DIR;
}

std::optional<fs::path> config_file(const fs::path& relative, const std::string& field) {
  std::string shown = relative.generic_string();  // quoted in place: GCC 12 misreads "\"" + s (-Wrestrict)
  shown.insert(shown.begin(), '"');
  shown.push_back('"');
  if (relative.empty() || relative.is_absolute())
    throw ConfigError(field, shown + " must be a path relative to the configs folder");
  std::error_code ec;
  const fs::path root = fs::canonical(config_dir(), ec);
  if (ec) throw ConfigError(field, "there is no configs folder to read " + shown + " from");
  const fs::path resolved = fs::canonical(root / relative, ec);  // every link followed
  if (ec == std::errc::no_such_file_or_directory) return std::nullopt;
  if (ec) throw ConfigError(field, shown + " in the configs folder cannot be resolved: " + ec.message());
  const fs::path inside = resolved.lexically_relative(root);
  if (inside.empty() || *inside.begin() == "..")
    throw ConfigError(field, shown + " leads outside the configs folder (links are followed); it is not read");
  return resolved;
}

std::filesystem::path reference_dir() {
  if (const char* dir = std::getenv("HVI_REFERENCE_DIR"); dir && *dir) return std::filesystem::path(dir);
  return std::filesystem::path(HVI_REFERENCE_DIR);
}

}  // namespace hvi
