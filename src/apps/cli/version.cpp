/// `delmesh --version`: the version and how this binary was built, so a report or a timing
/// can name the build it came from.

#include <string>

#include "apps/cli/commands.hpp"

#ifndef DELMESH_BUILD_TYPE
#define DELMESH_BUILD_TYPE ""
#endif
#ifndef DELMESH_BUILD_NATIVE
#define DELMESH_BUILD_NATIVE 0
#endif
#ifndef DELMESH_BUILD_SANITIZE
#define DELMESH_BUILD_SANITIZE 0
#endif

namespace delmesh::cli {

std::string version_text() {
  std::string text = std::string("delmesh ") + DELMESH_VERSION + "\n";
#if defined(__clang__)
  text += std::string("compiler  clang ") + __clang_version__ + "\n";
#elif defined(__GNUC__)
  text += std::string("compiler  gcc ") + __VERSION__ + "\n";
#else
  text += "compiler  unknown\n";
#endif
  const std::string type = DELMESH_BUILD_TYPE;
  text += "build     " + (type.empty() ? std::string("(no build type)") : type) + ", " +
          (DELMESH_BUILD_NATIVE ? "native (-march=native: runs on CPUs like the build machine's)"
                                : "portable") +
          "\n";
  text += std::string("sanitize  ") +
          (DELMESH_BUILD_SANITIZE ? "AddressSanitizer + UndefinedBehaviorSanitizer" : "none");
  return text;
}

}  // namespace delmesh::cli
