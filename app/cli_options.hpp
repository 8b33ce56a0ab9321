#pragma once
// Reading a command's options (SPEC §8): "--name VALUE" or "--name=VALUE", flags, and positional
// arguments. Anything unknown or incomplete is a ConfigError naming the option: exit status 2.
#include <string>
#include <vector>

#include "config_error.hpp"

namespace hvi::cli {

class OptionCursor {
 public:
  OptionCursor(const std::vector<std::string>& args, std::string command)
      : args_(args), command_(std::move(command)) {}

  bool next() { return ++i_ < args_.size(); }
  const std::string& arg() const { return args_[i_]; }
  // True when the current argument is --name or --name=...
  bool is(const std::string& name) const {
    const std::string& a = arg();
    return a == name || a.rfind(name + "=", 0) == 0;
  }
  // The value of the current option (after '=' or the next argument).
  std::string value() {
    const std::string& a = arg();
    const std::size_t eq = a.find('=');
    if (eq != std::string::npos) return a.substr(eq + 1);
    if (i_ + 1 >= args_.size()) throw ConfigError(a, "needs a value");
    return args_[++i_];
  }
  int positive_int(int hi) {
    const std::string name = arg().substr(0, arg().find('='));
    const std::string text = value();
    std::size_t used = 0;
    long n = 0;
    try { n = std::stol(text, &used); } catch (const std::exception&) { used = 0; }
    if (used != text.size() || n < 1 || n > hi)
      throw ConfigError(name, "must be an integer in [1, " + std::to_string(hi) + "] (got " + text + ")");
    return static_cast<int>(n);
  }
  [[noreturn]] void unknown() const { throw ConfigError(arg(), "unknown option for hvi " + command_); }
  bool is_option() const { return arg().size() > 1 && arg()[0] == '-'; }

 private:
  const std::vector<std::string>& args_;
  std::string command_;
  std::size_t i_ = static_cast<std::size_t>(-1);
};

}  // namespace hvi::cli
