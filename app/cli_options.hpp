#pragma once
// Reading a command's options (SPEC §8), the one reader every `hvi` command uses: "--name VALUE"
// or "--name=VALUE", flags, and positional arguments. Anything unknown or incomplete is a
// ConfigError naming the option: exit status 2.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "config_error.hpp"

namespace hvi::cli {

class OptionCursor {
 public:
  OptionCursor(const std::vector<std::string>& args, std::string command) : args_(args), command_(std::move(command)) {}

  bool next() { return ++i_ < args_.size(); }
  const std::string& arg() const { return args_[i_]; }
  // True when the current argument is --name or --name=...
  bool is(const std::string& name) const {
    const std::string& a = arg();
    return a == name || a.rfind(name + "=", 0) == 0;
  }
  // True when the current argument is exactly the flag (a flag takes no "=value").
  bool is_flag(const std::string& name) const { return arg() == name; }
  // The value of the current option (after '=' or the next argument).
  std::string value() {
    const std::string& a = arg();
    const std::size_t eq = a.find('=');
    if (eq != std::string::npos) return a.substr(eq + 1);
    if (i_ + 1 >= args_.size()) throw ConfigError(a, "needs a value");
    return args_[++i_];
  }
  std::string non_empty_value() {
    const std::string name = option_name();
    std::string v = value();
    if (v.empty()) throw ConfigError(name, "must not be empty");
    return v;
  }
  // How the bad value is shown in the message: `hvi validate piekutowski --jobs` has always quoted it.
  enum class Shown { bare, quoted };
  int integer_in(int lo, int hi, Shown shown = Shown::bare) {
    const std::string name = option_name();
    const std::string text = value();
    std::size_t used = 0;
    long n = 0;
    try {
      n = std::stol(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || n < lo || n > hi)
      throw ConfigError(name, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                                  (shown == Shown::quoted ? "\"" + text + "\"" : text) + ")");
    return static_cast<int>(n);
  }
  int positive_int(int hi, Shown shown = Shown::bare) { return integer_in(1, hi, shown); }
  double positive_seconds(double hi) {
    const std::string name = option_name();
    const std::string text = value();
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(x > 0) || x > hi)
      throw ConfigError(
          name, "must be a number of seconds in (0, " + std::to_string(static_cast<long>(hi)) + "] (got " + text + ")");
    return x;
  }
  // A positive number, scientific notation welcome ("2e11"), at most hi.
  double positive_number(double hi) {
    const std::string name = option_name();
    const std::string text = value();
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(x > 0) || x > hi) {
      char bound[32];
      std::snprintf(bound, sizeof bound, "%g", hi);
      throw ConfigError(name, "must be a number in (0, " + std::string(bound) + "] (got " + text + ")");
    }
    return x;
  }
  [[noreturn]] void unknown() const { throw ConfigError(arg(), "unknown option for hvi " + command_); }
  bool is_option() const { return arg().size() > 1 && arg()[0] == '-'; }

 private:
  // The current option without its "=value".
  std::string option_name() const { return arg().substr(0, arg().find('=')); }

  const std::vector<std::string>& args_;
  std::string command_;
  std::size_t i_ = static_cast<std::size_t>(-1);
};

}  // namespace hvi::cli
