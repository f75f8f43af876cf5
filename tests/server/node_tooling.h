// The pinned node tooling in openapi/ (`npm ci --prefix openapi`), which the
// schema-checking tests run. Missing on a developer's machine: the test skips
// with a message; under CI=true it fails, so a CI image without node cannot
// drop the checks while the run stays green.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "shared_data.h"

namespace graft::testing {

// True when `node` runs and every named package is installed under
// openapi_dir/node_modules.
inline bool node_tooling_installed(const std::filesystem::path& openapi_dir,
                                   std::initializer_list<const char*> packages) {
  if (std::system("node --version > /dev/null 2>&1") != 0) return false;
  for (const char* package : packages) {
    if (!std::filesystem::exists(openapi_dir / "node_modules" / package / "package.json")) return false;
  }
  return true;
}

// Runs `node SCRIPT ARGS...` (arguments already shell-quoted where needed),
// collecting stdout and stderr into `output`; returns node's exit status, or
// -1 when it could not run or was killed.
inline int run_node(const std::string& arguments, std::string& output) {
  FILE* pipe = popen(("node " + arguments + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace graft::testing

// Use first in a test body: returns from the test (skip, or failure under CI)
// when node or one of the packages is missing.
#define GRAFT_REQUIRE_NODE_TOOLING(openapi_dir, ...)                                                  \
  do {                                                                                                \
    if (!::graft::testing::node_tooling_installed((openapi_dir), {__VA_ARGS__})) {                    \
      if (::graft::testing::running_in_ci()) {                                                         \
        FAIL() << "CI=true but node or the pinned packages are missing: run npm ci --prefix "         \
               << (openapi_dir);                                                                      \
      }                                                                                               \
      GTEST_SKIP() << "node or the pinned packages are missing; run: npm ci --prefix " << (openapi_dir); \
    }                                                                                                 \
  } while (false)
