#include "path_redaction.hpp"

#include <algorithm>
#include <filesystem>

#include "data_dirs.hpp"

namespace hvi::server {
namespace {

namespace fs = std::filesystem;

// A folder as it may appear in a message: as given, absolute, and with links resolved.
std::vector<std::string> spellings(const fs::path& folder) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const fs::path& p : {fs::absolute(folder, ec).lexically_normal(), fs::weakly_canonical(folder, ec)}) {
    std::string text = p.string();
    while (text.size() > 1 && text.back() == '/') text.pop_back();
    if (text.size() > 1 && text.front() == '/') out.push_back(text);
  }
  return out;
}

// Where a path in a message may begin or end: not inside a longer path ("/tmp" is not the start of
// "/home/tmp/x", nor all of "/tmpfiles").
bool delimits(char c) {
  static const std::string delimiters = " \t\n'\"`(),:;<>[]{}=";
  return delimiters.find(c) != std::string::npos;
}

}  // namespace

PathRedaction::PathRedaction(const std::string& store_path) {
  const auto add = [&](const fs::path& folder, const std::string& as) {
    for (const std::string& text : spellings(folder)) {
      replacements_.emplace_back(text + "/", as.empty() ? "" : as + "/");
      replacements_.emplace_back(text, as.empty() ? "." : as);
    }
  };
  add(config_dir(), "configs");
  add(reference_dir(), "reference");
  std::error_code ec;
  add(fs::absolute(store_path, ec).parent_path(), "");
  add(fs::current_path(ec), "");
  std::stable_sort(replacements_.begin(), replacements_.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
}

std::string PathRedaction::operator()(std::string message) const {
  for (const auto& [path, as] : replacements_) {
    const bool folder_prefix = path.back() == '/';
    for (std::size_t at = message.find(path); at != std::string::npos;) {
      const std::size_t end = at + path.size();
      if ((at == 0 || delimits(message[at - 1])) &&
          (folder_prefix || end == message.size() || delimits(message[end]))) {
        message.replace(at, path.size(), as);
        at = message.find(path, at + as.size());
      } else {
        at = message.find(path, at + 1);
      }
    }
  }
  return message;
}

}  // namespace hvi::server
