// A fresh directory for one test under the system's temp directory, named after the
// test: removed when the test passes, kept (and its path printed) when it fails.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace gransweep::testing {

class ScratchDir {
 public:
  // <tmp>/gransweep-<kind>-<suite>-<test>-<pid>
  explicit ScratchDir(const std::string& kind = "test") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Appended piece by piece: "literal" + std::string trips GCC 12's false -Wrestrict.
    std::string name = "gransweep-";
    name.append(kind);
    if (info) name.append("-").append(info->test_suite_name()).append("-").append(info->name());
    name.append("-").append(std::to_string(::getpid()));
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure()) {
      std::printf("kept %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace gransweep::testing
