#include "solver_build.hpp"

#include "solver_fingerprint.hpp"  // generated into the build tree

namespace hvi {

const std::string& solver_build() {
  static const std::string build = std::string(HVI_VERSION) + "+" + HVI_SOLVER_FINGERPRINT;
  return build;
}

}  // namespace hvi
