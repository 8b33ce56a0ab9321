#include "json_document.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <set>
#include <vector>

namespace hvi {
namespace {

using nlohmann::json;

std::string too_large(std::size_t bytes) {
  return "is " + std::to_string(bytes) + " bytes; a JSON document may hold at most " +
         std::to_string(max_json_bytes >> 20) + " MiB";
}

// Follows the parser's events to know where it is: the path of every open container, the keys an
// object has given so far and the index of an array's next element. nlohmann's parser itself is
// iterative, but it keeps duplicate keys silently (the last one wins) and builds any depth, which
// the recursive walks after it cannot take; both are refused here, as the parser reaches them.
class DocumentGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start: open(event == json::parse_event_t::array_start); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end: open_.pop_back(); break;
      case json::parse_event_t::key: key(parsed.get_ref<const std::string&>()); break;
      case json::parse_event_t::value:
        if (!open_.empty() && open_.back().is_array) ++open_.back().next_index;
        break;
    }
    return true;  // keep everything: this guard refuses, it never filters
  }

 private:
  struct Container {
    bool is_array = false;
    std::string path;
    std::size_t next_index = 0;  // arrays
    std::set<std::string> keys;  // objects: the keys given so far
    std::string last_key;
  };

  // The path of the value starting now, inside the innermost open container.
  std::string next_path() {
    if (open_.empty()) return "";
    Container& parent = open_.back();
    if (parent.is_array) return parent.path + "[" + std::to_string(parent.next_index++) + "]";
    return parent.path.empty() ? parent.last_key : parent.path + "." + parent.last_key;
  }

  void open(bool is_array) {
    if (open_.size() + 1 > static_cast<std::size_t>(max_json_nesting))
      throw ConfigError("", "JSON nested deeper than " + std::to_string(max_json_nesting) + " levels");
    Container c;
    c.is_array = is_array;
    c.path = next_path();
    open_.push_back(std::move(c));
  }

  void key(const std::string& name) {
    Container& object = open_.back();
    object.last_key = name;
    if (!object.keys.insert(name).second)
      throw ConfigError(object.path.empty() ? name : object.path + "." + name,
                        "key given twice in one object (each key may appear once)");
  }

  std::vector<Container> open_;
};

// The whole of a regular file, at most max_json_bytes. The type is checked before opening (opening
// a device can act on it) and again on the open descriptor (the path may have changed in between);
// O_NONBLOCK keeps even that open from waiting for a FIFO's writer.
std::string read_regular_file(const std::string& path) {
  const auto refuse = [&](const std::string& why) { return ConfigError(path, why); };
  const auto refuse_type = [&](mode_t mode) {
    if (S_ISDIR(mode)) return refuse("is a directory, not a file");
    return refuse("is not a regular file (a FIFO, socket or device is not read)");
  };
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw refuse(std::string("cannot open file: ") + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw refuse_type(info.st_mode);
  if (static_cast<std::size_t>(info.st_size) > max_json_bytes) throw refuse(too_large(info.st_size));

  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw refuse(std::string("cannot open file: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) throw refuse_type(info.st_mode);

  // Read one byte past the limit, so a file that grew since stat is still refused.
  std::string text;
  char buffer[1 << 16];
  while (text.size() <= max_json_bytes) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw refuse(std::string("cannot read file: ") + std::strerror(errno));
    if (got == 0) return text;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  throw refuse(too_large(text.size()) + " (it grew while read)");
}

}  // namespace

json parse_json_document(std::string_view text) {
  if (text.size() > max_json_bytes) throw ConfigError("", too_large(text.size()));
  DocumentGuard guard;
  try {
    return json::parse(text.begin(), text.end(), std::ref(guard));
  } catch (const json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 2, column 7: ...".
    const std::string message = e.what();
    const std::size_t start = message.find("] ");
    throw ConfigError("", "invalid JSON: " + (start == std::string::npos ? message : message.substr(start + 2)));
  }
}

json load_json_file(const std::string& path) {
  const std::string text = read_regular_file(path);
  try {
    return parse_json_document(text);
  } catch (const ConfigError& e) {
    throw ConfigError(path, e.field.empty() ? e.reason : e.field + ": " + e.reason);
  }
}

}  // namespace hvi
