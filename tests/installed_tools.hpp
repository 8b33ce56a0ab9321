#pragma once
// Whether a command-line tool the tests read their output with (xmllint, h5dump, pvpython) is
// installed: a test that needs one skips, saying which, where it is missing.
#include <cstdlib>
#include <string>

inline bool have_tool(const char* name) {
  return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}
