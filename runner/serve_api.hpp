// The JSON of dem-sweep serve's API (README, "dem-sweep serve"): each call opens the
// database read-only afresh, so a page polled while dem-sweep run writes it sees the
// latest committed state. Strings from specs, scenes, errors and logs are passed on as
// JSON strings; the pages insert them as text.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace gransweep::runner {

// A request for something the database does not hold (HTTP 404).
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Json = nlohmann::ordered_json;

// GET /api/campaigns: every campaign with its job counts by state, core time and ETA.
Json api_campaigns(const std::string& db_path);
// GET /api/campaigns/<id>: the campaign (as above), its spec, swept parameters and the
// failed jobs with their errors and log tails.
Json api_campaign(const std::string& db_path, long long id);
// GET /api/campaigns/<id>/points: the campaign's rows of results_by_point.
Json api_points(const std::string& db_path, long long id);
// GET /api/campaigns/<id>/jobs: one row per job of the campaign.
Json api_jobs(const std::string& db_path, long long id);
// GET /api/jobs/<hash>: the job, its scene, summary, campaigns and run-directory files.
Json api_job(const std::string& db_path, const std::string& hash);
// GET /api/jobs/<hash>/series: the columns of its series.h5.
Json api_series(const std::string& db_path, const std::string& hash);

}  // namespace gransweep::runner
