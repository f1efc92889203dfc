#include "precision.hpp"

#include <algorithm>
#include <cmath>

#include "gransweep/json_input.hpp"
#include "point_view.hpp"
#include "results_view.hpp"
#include "sweep_spec.hpp"
#include "t_quantile.hpp"

namespace gransweep::runner {
namespace {

using Json = nlohmann::json;

constexpr const char* kPointOfJob = "json_remove(c.params_json, '$.\"/specimen/seed\"')";

std::optional<double> real_or_none(const Statement& s, int column) {
  if (s.column_null(column)) return std::nullopt;
  return std::stod(s.column_text(column));
}

struct PrecisionCampaign {
  long long id = 0;
  std::string name, spec_text, spec_hash;
  PrecisionTarget target;
};

std::vector<PrecisionCampaign> precision_campaigns(CampaignDb& db, long long only) {
  Statement s(db.handle(),
              "SELECT id, name, spec_json, spec_hash FROM campaigns WHERE "
              "json_extract(spec_json, '$.precision') IS NOT NULL AND (? = 0 OR id = ?) "
              "ORDER BY id");
  s.bind(1, only).bind(2, only);
  std::vector<PrecisionCampaign> out;
  while (s.step()) {
    PrecisionCampaign c{s.column_int(0), s.column_text(1), s.column_text(2), s.column_text(3), {}};
    c.target = *precision_target(parse_json_input(c.spec_text));
    out.push_back(std::move(c));
  }
  return out;
}

// The next jobs of one point: seeds after the highest it has, on the scene of one of its
// jobs with only the seed changed.
std::vector<SweepJob> next_repeats(CampaignDb& db, long long campaign, const PointProgress& p,
                                   long long count) {
  Statement s(db.handle(),
              (std::string("SELECT j.scene_json, max(json_extract(c.params_json, "
                           "'$.\"/specimen/seed\"')) FROM campaign_jobs c JOIN jobs j ON "
                           "j.hash = c.job_hash WHERE c.campaign_id = ? AND ") +
               kPointOfJob + " = ?")
                  .c_str());
  s.bind(1, campaign).bind(2, p.key);
  if (!s.step() || s.column_null(1)) return {};
  const Json scene = parse_json_input(s.column_text(0));  // copied below: bounded depth
  const auto highest = static_cast<std::uint64_t>(s.column_int(1));
  std::vector<SweepJob> jobs;
  for (long long i = 1; i <= count; ++i) {
    Json next = scene;
    const std::uint64_t seed = highest + static_cast<std::uint64_t>(i);
    next["specimen"]["seed"] = seed;
    Json params = p.point;
    params["/specimen/seed"] = seed;
    jobs.push_back(make_job(next.dump(), "", std::move(params)));
  }
  return jobs;
}

}  // namespace

std::optional<PrecisionTarget> precision_target(const Json& spec) {
  const auto it = spec.find("precision");
  if (it == spec.end()) return std::nullopt;
  PrecisionTarget t;
  t.statistic = it->at("statistic").get<std::string>();
  t.ci95 = it->at("ci95").get<double>();
  t.min_repeats = it->value("min_repeats", t.min_repeats);
  t.max_repeats = it->value("max_repeats", t.max_repeats);
  return t;
}

std::optional<PrecisionTarget> campaign_precision(CampaignDb& db, long long campaign) {
  const auto found = precision_campaigns(db, campaign);
  if (found.empty() || found[0].id != campaign) return std::nullopt;
  return found[0].target;
}

long long next_job_count(const PrecisionTarget& target, long long jobs, long long n,
                         std::optional<double> sd) {
  if (jobs >= target.max_repeats) return jobs;
  long long want = jobs + 1;
  if (n >= 2 && sd) {
    long long m = n;
    while (m < target.max_repeats &&
           t975(m - 1) * *sd / std::sqrt(static_cast<double>(m)) > target.ci95) {
      ++m;
    }
    want = std::max(want, jobs + (m - n));
  }
  return std::min({want, 2 * jobs, target.max_repeats});
}

std::vector<PointProgress> precision_progress(CampaignDb& db, long long campaign,
                                              const PrecisionTarget& target) {
  std::vector<PointProgress> out;
  {
    Statement s(db.handle(),
                (std::string("SELECT ") + kPointOfJob +
                 " AS point, count(*), sum(j.state IN ('pending', 'running')), "
                 "sum(j.state = 'cancelled') FROM campaign_jobs c JOIN jobs j ON j.hash = "
                 "c.job_hash WHERE c.campaign_id = ? GROUP BY point ORDER BY point")
                    .c_str());
    s.bind(1, campaign);
    while (s.step()) {
      PointProgress p;
      p.key = s.column_text(0);
      p.point = parse_json_input(p.key);  // dumped by status: bounded depth
      p.jobs = s.column_int(1);
      p.unfinished = s.column_int(2);
      p.cancelled = s.column_int(3);
      out.push_back(std::move(p));
    }
  }
  const std::string x = target.statistic.substr(0, target.statistic.rfind("_mean"));
  const std::string sql = "SELECT point, n, core_seconds, " + sql_identifier(x + "_sd") + ", " +
                          sql_identifier(x + "_ci95") + " FROM (" +
                          results_by_point_select(db.handle()) + ") WHERE campaign_id = ?";
  Statement s(db.handle(), sql.c_str());
  s.bind(1, campaign);
  while (s.step()) {
    const std::string key = s.column_text(0);
    auto p =
        std::find_if(out.begin(), out.end(), [&](const PointProgress& q) { return q.key == key; });
    if (p == out.end()) continue;
    p->n = s.column_int(1);
    p->core_seconds = real_or_none(s, 2).value_or(0.0);
    if (p->n >= 2) {
      p->sd = real_or_none(s, 3);
      p->ci95 = real_or_none(s, 4);
    }
  }
  for (PointProgress& p : out) {
    if (p.cancelled > 0) {
      p.verdict = "cancelled";
    } else if (p.unfinished > 0) {
      p.verdict = "running";
    } else if (p.ci95 && *p.ci95 <= target.ci95) {
      p.verdict = "met";
    } else if (p.jobs >= target.max_repeats) {
      p.verdict = "max_repeats reached";
    } else {
      p.verdict = "growing";
    }
  }
  return out;
}

std::size_t grow_precision_points(CampaignDb& db, long long campaign) {
  std::size_t added = 0;
  for (const PrecisionCampaign& c : precision_campaigns(db, campaign)) {
    Sweep more;
    more.name = c.name;
    more.spec_text = c.spec_text;
    more.spec_hash = c.spec_hash;
    for (const PointProgress& p : precision_progress(db, c.id, c.target)) {
      if (p.verdict != "growing") continue;
      const long long next = next_job_count(c.target, p.jobs, p.n, p.sd);
      for (SweepJob& job : next_repeats(db, c.id, p, next - p.jobs)) {
        more.jobs.push_back(std::move(job));
      }
    }
    if (more.jobs.empty()) continue;
    more.points = more.jobs.size();
    db.submit(more, /*rerun_stale=*/false);
    added += more.jobs.size();
  }
  return added;
}

}  // namespace gransweep::runner
