// Ingesting a finished run directory into the campaign database.
//
// dem-run writes <run_dir>/summary.json atomically, last. The runner reads it and stores,
// in ONE transaction: the results row (each generated column of result_columns.hpp from
// its path in the summary, and the whole text as summary_json), the provenance row, and the job's
// state done (finished, exit_code 0, code_version). Both rows are INSERT OR REPLACE keyed by the
// job hash, so a crash between the worker finishing and the ingest only means the next runner
// ingests again.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/summary_file.hpp"

namespace gransweep::runner {

class CampaignDb;

// read_summary, SummaryError: gransweep/summary_file.hpp (the contract).
using gransweep::read_summary;
using gransweep::RunSummary;
using gransweep::SummaryError;

// Stores a summary as the result of the job (see above). scene_json: the job's scene
// (for the provenance seed). Throws DbError.
void ingest_summary(CampaignDb& db, const std::string& job_hash, const std::string& scene_json,
                    const RunSummary& summary);

}  // namespace gransweep::runner
