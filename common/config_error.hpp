#pragma once
// The one exception for bad input (SPEC §8): it names the offending field, so the command line can
// print one line saying exactly what to fix, and the HTTP layer can return it as a 4xx body.
#include <stdexcept>
#include <string>

namespace hvi {

struct ConfigError : std::runtime_error {
  std::string field;  // dotted path ("projectile.diameter_mm", "blocks[1].cells") or a file path
  std::string reason;  // the message without the field: "must be > 0 and <= 100 (got -1)"

  ConfigError(std::string field_, std::string reason_)
      : std::runtime_error(one_line(field_.empty() ? reason_ : field_ + ": " + reason_)),
        field(std::move(field_)),
        reason(std::move(reason_)) {}

 private:
  // The CLI contract is one line on stderr; a file name or parser message must not break it.
  static std::string one_line(std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return s;
  }
};

}  // namespace hvi
