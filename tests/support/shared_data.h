// Where the tests find the shared public data (VSI-Bench), and what a test does
// when it is missing: on a developer's machine it skips with a message; under
// CI=true it fails, so a wrong GRAFT_SHARED_DIR or a clone that is not beside
// shared/ cannot drop every real-data check while the run stays green.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace graft::testing {

// $GRAFT_SHARED_DIR when set (lets a run point elsewhere without a rebuild),
// else the folder configured at build time.
inline std::filesystem::path shared_dir() {
  const char* override_dir = std::getenv("GRAFT_SHARED_DIR");
  if (override_dir != nullptr && *override_dir != '\0') return override_dir;
  return GRAFT_SHARED_DIR;
}

inline std::filesystem::path vsibench_dir() { return shared_dir() / "data" / "vsibench"; }
// Real public scene graphs (a Spark-DSG JSON, a Matterport3D .house file).
inline std::filesystem::path scenegraphs_dir() { return shared_dir() / "data" / "scenegraphs"; }

// CI systems (GitHub Actions, GitLab, ...) set CI=true.
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace graft::testing

// Use first in a test body: returns from the test (skip, or failure under CI)
// when `folder` is not a directory.
#define GRAFT_REQUIRE_SHARED_FOLDER(folder)                                                 \
  do {                                                                                      \
    const std::filesystem::path graft_required_folder_ = (folder);                          \
    if (!std::filesystem::is_directory(graft_required_folder_)) {                           \
      if (::graft::testing::running_in_ci()) {                                                \
        FAIL() << "shared data missing under CI=true: " << graft_required_folder_           \
               << " (set GRAFT_SHARED_DIR, or clone beside shared/)";                       \
      }                                                                                     \
      GTEST_SKIP() << "shared data not found at " << graft_required_folder_                 \
                   << " (set GRAFT_SHARED_DIR, or clone beside shared/)";                   \
    }                                                                                       \
  } while (false)

// The VSI-Bench questions and meta folders, which every real-data test reads.
#define GRAFT_REQUIRE_VSIBENCH()                                                            \
  do {                                                                                      \
    GRAFT_REQUIRE_SHARED_FOLDER(::graft::testing::vsibench_dir() / "meta");                   \
    GRAFT_REQUIRE_SHARED_FOLDER(::graft::testing::vsibench_dir() / "questions");              \
  } while (false)
