#include "job_queue.hpp"

#include "campaign_db.hpp"
#include "executor.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/run_dir_names.hpp"
#include "run_dir.hpp"

namespace gransweep::runner {

std::string in_scope(const std::string& head, const std::string& tail) {
  return head +
         "(?1 = 0 OR hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign_id = ?1) OR "
         "hash IN (SELECT d.depends_on FROM jobs d JOIN campaign_jobs c ON c.job_hash = d.hash "
         "WHERE c.campaign_id = ?1))" +
         tail;
}

std::vector<ClaimedJob> claim_jobs(CampaignDb& db, long long campaign, long long n,
                                   const std::string& host,
                                   const std::filesystem::path& runs_root) {
  std::vector<ClaimedJob> claimed;
  Transaction t(db);
  for (const char* dep_state : {"failed", "cancelled"}) {
    Statement u(db.handle(),
                in_scope("UPDATE jobs SET state = ?2, exit_code = NULL, "
                         "error = 'specimen job ' || depends_on || ' ' || ?2 || "
                         "coalesce(char(10) || (SELECT s.error FROM jobs s WHERE s.hash = "
                         "jobs.depends_on), ''), "
                         "finished = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') "
                         // +state: driven by jobs_by_dependency from the (few) failed
                         // specimen jobs, not by every pending job.
                         "WHERE +state = 'pending' AND depends_on IN "
                         "(SELECT hash FROM jobs WHERE state = ?2 AND role = 'specimen') AND ")
                    .c_str());
    u.bind(1, campaign).bind(2, std::string(dep_state));
    u.run();
  }
  // Specimen jobs first, then run jobs, each in rowid order: two queries that read the
  // state index in order and stop at the limit (one ORDER BY role would sort every
  // pending job on every claim: 7 ms per claim at 10,000 jobs).
  for (const char* role : {"specimen", "run"}) {
    if (static_cast<long long>(claimed.size()) >= n) break;
    Statement s(db.handle(), in_scope("SELECT hash, scene_json, attempts, role, depends_on FROM "
                                      "jobs WHERE state = 'pending' AND role = ?3 AND "
                                      "(depends_on IS NULL OR depends_on IN (SELECT hash FROM "
                                      "jobs WHERE state = 'done')) AND ",
                                      " ORDER BY rowid LIMIT ?2")
                                 .c_str());
    s.bind(1, campaign)
        .bind(2, n - static_cast<long long>(claimed.size()))
        .bind(3, std::string(role));
    while (s.step()) {
      claimed.push_back({s.column_text(0), s.column_text(1), s.column_int(2) + 1,
                         s.column_text(3) == "specimen", s.column_text(4)});
    }
  }
  Statement u(db.handle(),
              "UPDATE jobs SET state = 'running', attempts = attempts + 1, pid = NULL, "
              "slurm_job = NULL, host = ?, started = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), "
              "finished = NULL, run_dir = ? WHERE hash = ?");
  for (const ClaimedJob& c : claimed) {
    u.bind(1, host).bind(2, db.stored_run_dir(runs_root / c.hash)).bind(3, c.hash);
    u.run();
  }
  t.commit();
  return claimed;
}

void mark_job(CampaignDb& db, const std::string& hash, const std::string& state,
              std::optional<long long> exit_code, const std::string& error, bool undo_claim) {
  Statement u(db.handle(),
              "UPDATE jobs SET state = ?, exit_code = ?, error = ?, "
              "finished = CASE WHEN ? = 'pending' THEN NULL ELSE "
              "strftime('%Y-%m-%dT%H:%M:%SZ', 'now') END, "
              "attempts = CASE WHEN ? THEN max(attempts - 1, 0) ELSE attempts END "
              "WHERE hash = ? AND state = 'running'");
  u.bind(1, state);
  if (exit_code) {
    u.bind(2, *exit_code);
  } else {
    u.bind_null(2);
  }
  u.bind(3, error).bind(4, state).bind(5, static_cast<long long>(undo_claim)).bind(6, hash);
  u.run();
}

long long job_attempts(CampaignDb& db, const std::string& hash) {
  Statement s(db.handle(), "SELECT attempts FROM jobs WHERE hash = ?");
  s.bind(1, hash);
  return s.step() ? s.column_int(0) : 0;
}

std::string state_after_failure(long long code, long long attempts) {
  const bool deterministic = exit_code::deterministic_failure(code);
  return !deterministic && attempts < kMaxAttempts ? "pending" : "failed";
}

void record_failed_attempt(CampaignDb& db, const std::string& hash,
                           const std::filesystem::path& run_dir, const FailedAttempt& attempt) {
  remove_partial_files(run_dir);
  std::error_code ec;
  if (attempt.resumed && !attempt.killed)
    std::filesystem::remove(run_dir / gransweep::run_dir::kCheckpoint, ec);
  mark_job(db, hash, state_after_failure(attempt.exit_code.value_or(-1), job_attempts(db, hash)),
           attempt.exit_code, attempt.error);
}

}  // namespace gransweep::runner
