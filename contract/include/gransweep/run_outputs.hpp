// The output files of a run directory and their checksums. dem-run records them in
// summary.json ("outputs") just before writing it, so whoever reads the directory later
// (the runner's ingest) can tell a complete file from a truncated or corrupt one.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace gransweep {

// {"series.h5": {"bytes": N, "sha256": "<hex>"}, ...} for the *.h5 and *.xmf files of
// dir, except checkpoint.h5 (removed once the run is complete) and temporaries.
nlohmann::json output_manifest(const std::string& dir);

// Empty when every file of the manifest is in dir with its size and checksum; else the
// first problem, in plain words ("series.h5 is corrupt: ...").
std::string check_outputs(const std::string& dir, const nlohmann::json& manifest);

}  // namespace gransweep
