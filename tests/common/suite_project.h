// A test suite that shares one folder and one project file among its tests:
// derive as `class Suite : public testing::SuiteProject<Suite>` and set dir_
// and db_ (both new-allocated) in Suite::SetUpTestSuite. TearDownTestSuite
// removes the folder and frees both. Each Suite has members of its own (the
// template parameter), so two suites in one test executable do not share them.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace motive::testing {

template <class Suite>
class SuiteProject : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete db_;
  }
  inline static std::filesystem::path* dir_ = nullptr;
  inline static std::string* db_ = nullptr;
};

}  // namespace motive::testing
