#include "grasp/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace grasp::internal {

void AbortOnFailedCheck(const char* condition, const char* file, int line,
                        const std::string& message) {
  std::fprintf(stderr, "libgrasp internal error: %s:%d: check '%s' failed: %s\n", file, line,
               condition, message.c_str());
  std::abort();
}

}  // namespace grasp::internal
