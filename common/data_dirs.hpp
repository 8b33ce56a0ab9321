#pragma once
// Where the product finds the files it reads but does not write: the configs (materials, scenes,
// campaigns; docs/scene-format.md) and the reference data (experiments, published results and
// test vectors; reference/README.md). Each is an environment variable when set, else the folder
// of the source tree it was built from, so a fresh clone works with nothing beside it.
#include <filesystem>
#include <optional>
#include <string>

namespace hvi {

// $HVI_CONFIG_DIR if set, else the source tree's configs/.
std::string config_dir();

// A file named relative to the configs folder ("materials/aa6061-t6.json", or a campaign's
// "campaigns/../scenes/whipple.json"), resolved after following every link: nullopt when there is
// no such file, else its resolved path, which must lie inside the resolved configs folder — a link
// that leads out of it (passwd.json -> /etc/passwd) is refused before anything is read. Refusals are
// ConfigErrors naming `field`; they show `relative` as given, never the server's absolute paths.
std::optional<std::filesystem::path> config_file(const std::filesystem::path& relative, const std::string& field);

// $HVI_REFERENCE_DIR if set, else the source tree's reference/.
std::filesystem::path reference_dir();

}  // namespace hvi
