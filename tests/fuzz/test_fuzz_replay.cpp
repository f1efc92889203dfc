// Every file of fuzz/corpus/<target>/ and fuzz/regressions/<target>/ through the fuzz
// target's body, in the normal build: each must load or be refused with the documented
// exception (InvalidInput, WhereError), and no other exception may escape.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;

struct Target {
  const char* name;  // the directory under fuzz/corpus and fuzz/regressions
  int (*run)(const std::uint8_t*, std::size_t);
};

void PrintTo(const Target& target, std::ostream* os) {
  *os << target.name;
}

// The regular files of dir, sorted (none when dir does not exist).
std::vector<fs::path> inputs(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FuzzReplay : public testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, CorpusAndRegressions) {
  const Target& target = GetParam();
  const fs::path root = GRANSWEEP_FUZZ_DIR;
  std::vector<fs::path> files = inputs(root / "corpus" / target.name);
  // An empty corpus would make this test pass vacuously.
  ASSERT_FALSE(files.empty()) << "no inputs in " << (root / "corpus" / target.name);
  const std::vector<fs::path> regressions = inputs(root / "regressions" / target.name);
  files.insert(files.end(), regressions.begin(), regressions.end());

  for (const fs::path& file : files) {
    const std::string data = bytes_of(file);
    try {
      target.run(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << ": unexpected exception: " << e.what();
    } catch (...) {
      ADD_FAILURE() << file << ": unexpected exception of a non-std type";
    }
  }
  RecordProperty("inputs", static_cast<int>(files.size()));
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay,
                         testing::Values(Target{"scene_loader", gransweep::fuzz::scene_loader},
                                         Target{"sweep_loader", gransweep::fuzz::sweep_loader},
                                         Target{"where", gransweep::fuzz::where}),
                         [](const testing::TestParamInfo<Target>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
