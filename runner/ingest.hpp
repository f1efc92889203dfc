// Ingesting a finished run directory into the campaign database.
//
// dem-run writes <run_dir>/summary.json atomically, last. The runner reads it and stores,
// in ONE transaction: the results row (every column of the results table whose name is a
// flat summary key, energy_fraction.X as energy_fraction_X, the whole text as
// summary_json), the provenance row, and the job's state done (finished, exit_code 0,
// code_version). Both rows are INSERT OR REPLACE keyed by the job hash, so a crash
// between the worker finishing and the ingest only means the next runner ingests again.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace gransweep::runner {

class CampaignDb;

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

// Stores a summary as the result of the job (see above). scene_json: the job's scene
// (for the provenance seed). Throws DbError.
void ingest_summary(CampaignDb& db, const std::string& job_hash, const std::string& scene_json,
                    const RunSummary& summary);

}  // namespace gransweep::runner
