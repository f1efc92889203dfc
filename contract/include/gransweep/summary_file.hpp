// Reading a run directory's summary.json back (the runner's ingest, dem-sweep serve): the
// run's contract with its reader. dem-run writes it atomically, last, after the files it
// lists under "outputs"; a reader takes it only if it parses strictly, holds to
// summary.schema.json and every output file is there as the run wrote it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace gransweep {

// summary.json is missing, not JSON, or not a run summary ("summary.json missing or
// unreadable: ..."), or an output file it lists is missing, truncated or corrupt
// ("series.h5 is corrupt: ..."). what() is the reason as stored in jobs.error.
class SummaryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunSummary {
  nlohmann::json json;
  std::string text;
};

// A summary is a few kB (a free scene's final_state up to a few MB); anything larger is
// not one, and is not read into memory.
constexpr std::uintmax_t kMaxSummaryBytes = 64ull << 20;

// Reads and checks <run_dir>/summary.json. Throws SummaryError.
RunSummary read_summary(const std::filesystem::path& run_dir);

}  // namespace gransweep
