// A GoogleTest suite that shares one mock-model-server process across its
// tests (starting one per test would dominate the run) and resets it before
// each test, so no script or recorded request leaks into the next one.
//
//   class RetryTest : public mock_model::MockSuite<RetryTest> {};
//   class NamedTest : public mock_model::MockSuite<NamedTest> {
//    public:
//     static std::vector<std::string> mock_args() { return {"--model", "served-vlm"}; }
//   };
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mock_process.h"

namespace mock_model {

template <typename Suite>
class MockSuite : public ::testing::Test {
 public:
  // The server's extra command-line arguments; a suite hides this to change them.
  static std::vector<std::string> mock_args() { return {}; }

 protected:
  static void SetUpTestSuite() { mock_ = new MockProcess(Suite::mock_args()); }
  static void TearDownTestSuite() {
    delete mock_;
    mock_ = nullptr;
  }
  void SetUp() override { mock_->reset(); }

  static inline MockProcess* mock_ = nullptr;
};

}  // namespace mock_model
