// summary.json: the run directory's contract with the runner (schemas/summary.schema.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/atomic_file.hpp"  // write_file_atomically, for summary.json
#include "gransweep/energy_ledger.hpp"
#include "gransweep/stable_dt.hpp"
#include "gransweep/system.hpp"
#include "gransweep/version.hpp"  // version_line, code_version for the provenance

namespace gransweep {

nlohmann::json energy_json(const EnergyLedger& ledger);
nlohmann::json time_step_json(double dt, const StableStep& stable);
nlohmann::json particle_state_json(const Particles& particles);
// {"code_version", "compiler", "host"} of this run (version.hpp).
nlohmann::json provenance_json();

// summary.json, written atomically after checking that every number in it is finite (a
// NaN or inf would be written as null): one that is not is a numerical failure naming its
// JSON pointer, and no summary is written.
void write_summary(const std::string& path, const nlohmann::json& summary);

}  // namespace gransweep
