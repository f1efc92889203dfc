#include "run_display.hpp"

#include <unistd.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <queue>
#include <sstream>

#include "campaign_db.hpp"
#include "gransweep/exit_codes.hpp"
#include "job_queue.hpp"

namespace gransweep::runner {

JobCounts scope_counts(CampaignDb& db, long long campaign, const char* role) {
  JobCounts out = {{"pending", 0}, {"running", 0}, {"done", 0}, {"failed", 0}, {"cancelled", 0}};
  Statement s(db.handle(),
              in_scope("SELECT state, count(*) FROM jobs WHERE (?2 IS NULL OR role = ?2) AND ",
                       " GROUP BY state"));
  s.bind(1, campaign);
  if (role) {
    s.bind(2, std::string(role));
  } else {
    s.bind_null(2);
  }
  while (s.step()) out[s.column_text(0)] = s.column_int(1);
  return out;
}

std::string finished_line(const JobCounts& c, const JobCounts& specimens) {
  std::string line = "dem-sweep: finished: " + std::to_string(c.at("done")) + " done, " +
                     std::to_string(c.at("failed")) + " failed";
  if (c.at("cancelled")) line += ", " + std::to_string(c.at("cancelled")) + " cancelled";
  const long long prepared = specimens.at("done"), unprepared = specimens.at("failed");
  if (prepared + unprepared > 0) {
    line += "; shared specimens: " + std::to_string(prepared) + " prepared";
    if (unprepared) line += ", " + std::to_string(unprepared) + " failed";
  }
  if (c.at("failed") || unprepared)
    line += " (dem-sweep status lists the failures, dem-sweep retry queues them again)";
  return line;
}

int finished_exit_code(const JobCounts& c, const JobCounts& specimens) {
  return c.at("failed") + specimens.at("failed") > 0 ? exit_code::kJobsFailed : exit_code::kDone;
}

ProgressDisplay::ProgressDisplay(bool quiet, std::string running_label)
    : quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      running_label_(std::move(running_label)),
      start_(Clock::now()),
      last_finish_(start_) {}

std::optional<double> campaign_eta(const std::vector<RunningJob>& running, long long pending,
                                   int workers, std::optional<double> mean_job) {
  // Min-heap of the times the workers become free.
  std::priority_queue<double, std::vector<double>, std::greater<double>> free_at;
  double end = 0;
  for (const RunningJob& j : running) {
    double left = 0;
    if (j.remaining) {
      left = std::max(0.0, *j.remaining);
    } else if (mean_job) {
      left = std::max(0.0, *mean_job - j.elapsed);
    } else {
      return std::nullopt;
    }
    free_at.push(left);
    end = std::max(end, left);
  }
  if (pending == 0) return end;
  if (!mean_job) return std::nullopt;
  for (int k = static_cast<int>(running.size()); k < std::max(1, workers); ++k) free_at.push(0);
  for (long long k = 0; k < pending; ++k) {
    const double t = free_at.top() + *mean_job;
    free_at.pop();
    free_at.push(t);
    end = std::max(end, t);
  }
  return end;
}

void ProgressDisplay::job_finished(std::optional<double> seconds) {
  ++finished_;
  last_finish_ = Clock::now();
  if (seconds) {
    timed_seconds_ += *seconds;
    ++timed_;
  }
}

bool ProgressDisplay::due(bool final) const {
  return !quiet_ && (final || Clock::now() - last_shown_ >= std::chrono::seconds(1));
}

void ProgressDisplay::update(const JobCounts& c, const JobCounts& specimens, bool final,
                             const std::vector<RunningJob>* running, int workers) {
  if (!due(final)) return;
  const auto now = Clock::now();
  std::ostringstream line;
  line << "done " << c.at("done") << " / " << running_label_ << " " << c.at("running")
       << " / failed " << c.at("failed") << " / pending " << c.at("pending");
  const long long preparing = specimens.at("running") + specimens.at("pending");
  if (preparing) line << " (shared specimens to prepare first: " << preparing << ")";
  const std::string counts_text = line.str();
  line << ", ETA ";
  const long long left = c.at("pending") + c.at("running") + preparing;
  const std::optional<double> mean_job =
      timed_ > 0 ? std::optional<double>(timed_seconds_ / static_cast<double>(timed_))
                 : std::nullopt;
  const std::optional<double> eta =
      running ? campaign_eta(*running, c.at("pending") + specimens.at("pending"), workers, mean_job)
              : std::nullopt;
  if (left == 0) {
    line << "0 s";
  } else if (eta) {
    line << static_cast<long long>(*eta + 0.5) << " s";
  } else if (finished_ > 0 && !running) {
    const double per_job = std::chrono::duration<double>(last_finish_ - start_).count() /
                           static_cast<double>(finished_);
    const double since = std::chrono::duration<double>(now - last_finish_).count();
    line << static_cast<long long>(std::max(0.0, per_job * static_cast<double>(left) - since) + 0.5)
         << " s";
  } else {
    line << "--";
  }
  last_shown_ = now;
  if (tty_) {
    std::cerr << "\r" << line.str() << "\033[K" << (final ? "\n" : "") << std::flush;
  } else if (counts_text != last_counts_ || final) {
    std::cerr << line.str() << "\n" << std::flush;
  }
  last_counts_ = counts_text;
}

}  // namespace gransweep::runner
