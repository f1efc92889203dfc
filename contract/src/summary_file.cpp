#include "gransweep/summary_file.hpp"

#include "gransweep/embedded_schemas.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/json_schema.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/run_dir_file.hpp"
#include "gransweep/run_dir_names.hpp"
#include "gransweep/run_outputs.hpp"

namespace gransweep {

RunSummary read_summary(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / gransweep::run_dir::kSummary;
  const std::string prefix = "summary.json missing or unreadable: ";
  RunSummary out;
  try {
    out.text = read_run_dir_file(path, kMaxSummaryBytes);
    out.json = parse_json_input(out.text);
  } catch (const RunDirFileError& e) {
    throw SummaryError(prefix + e.what());
  } catch (const InvalidInput& e) {  // nested too deep, a key twice, a NUL
    throw SummaryError(prefix + echoed(path.string()) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw SummaryError(prefix + echoed(path.string()) + ": " + echoed(e.what()));
  }
  if (!out.json.is_object()) throw SummaryError(prefix + path.string() + ": not a JSON object");
  for (const char* key : {"kind", "particles", "wall_seconds", "provenance"}) {
    if (!out.json.contains(key)) {
      throw SummaryError(prefix + path.string() + ": no \"" + key + "\" (not a run summary)");
    }
  }
  // The contract itself: the result columns and every reader rely on it.
  if (const auto errors = validate_against_schema(out.json, schemas::kSummarySchema);
      !errors.empty()) {
    throw SummaryError(
        prefix + path.string() +
        ": does not hold to summary.schema.json: " + echoed(errors.front()) +
        (errors.size() > 1 ? " (and " + std::to_string(errors.size() - 1) + " more)" : ""));
  }
  // The files the run wrote must be there as it wrote them (a disk fault, a truncating
  // copy, a stray write would otherwise be ingested as a good result).
  if (const auto outputs = out.json.find("outputs"); outputs != out.json.end()) {
    const std::string problem = check_outputs(run_dir.string(), *outputs);
    if (!problem.empty()) throw SummaryError(problem + " (in " + run_dir.string() + ")");
  }
  return out;
}

}  // namespace gransweep
