#pragma once
// What an answer over HTTP may say about where the server keeps its files (issue 14): nothing.
// Messages from below — the store, material and scene files — name the files they are about by
// absolute path, which helps on the command line and tells a remote client the server's folders. The
// API passes every message through this, which writes the server's own folders the way a client
// knows them: the configs folder as "configs/", the reference data as "reference/", the store and
// the working directory as nothing (so the store is its file name).
#include <string>
#include <utility>
#include <vector>

namespace hvi::server {

class PathRedaction {
 public:
  explicit PathRedaction(const std::string& store_path);
  std::string operator()(std::string message) const;

 private:
  std::vector<std::pair<std::string, std::string>> replacements_;  // longest first
};

}  // namespace hvi::server
