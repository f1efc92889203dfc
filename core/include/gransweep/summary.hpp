// summary.json: the run directory's contract with the runner (schemas/summary.schema.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "gransweep/energy_ledger.hpp"
#include "gransweep/stable_dt.hpp"
#include "gransweep/system.hpp"

namespace gransweep {

nlohmann::json energy_json(const EnergyLedger& ledger);
nlohmann::json time_step_json(double dt, const StableStep& stable);
nlohmann::json particle_state_json(const Particles& particles);
nlohmann::json provenance_json();

// What --version prints: "<program> <git describe> (<compiler>)".
std::string version_line(const std::string& program);

// Writes text to path through a temporary file in the same directory and a rename, so
// a reader sees either the old file or the whole new one, never a partial write.
// summary.json, written atomically after checking that every number in it is finite (a
// NaN or inf would be written as null): one that is not is a numerical failure naming its
// JSON pointer, and no summary is written.
void write_summary(const std::string& path, const nlohmann::json& summary);

void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace gransweep
