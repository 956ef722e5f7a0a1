#include "study/runner/case_runner.hpp"

#include <chrono>
#include <exception>
#include <optional>
#include <set>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "study/runner/interrupt.hpp"
#include "study/store/case_figures.hpp"

namespace tkasim::study {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::size_t RunSummary::countWith(CaseStatus status) const {
  std::size_t count = 0;
  for (const CaseOutcome& outcome : outcomes) count += outcome.status == status ? 1 : 0;
  return count;
}

std::size_t RunSummary::countNotCompleted() const {
  std::size_t count = 0;
  for (const CaseOutcome& outcome : outcomes) {
    count += isFinished(outcome.status) && outcome.status != CaseStatus::Completed ? 1 : 0;
  }
  return count;
}

std::string findResultProblem(const RunResult& result) {
  std::set<std::string> names;
  for (const Channel& channel : result.channels) {
    if (channel.values.size() != result.sampleCount()) {
      return "channel '" + channel.name + "' has " + std::to_string(channel.values.size()) +
             " samples, '" + result.channels.front().name + "' has " +
             std::to_string(result.sampleCount());
    }
    if (channel.name.empty() || channel.name.find('/') != std::string::npos ||
        channel.name == "." || channel.name == "..") {
      return "channel name '" + channel.name + "' cannot be stored";
    }
    if (!names.insert(channel.name).second) return "channel '" + channel.name + "' appears twice";
  }
  return {};
}

int resolveThreadCount(int requested) {
  return requested > 0 ? requested : tbb::info::default_concurrency();
}

CaseRecord runCaseJob(const CaseJob& job, std::size_t job_index, const JobFunction& run_job,
                      const RowFinisher& finish_row) {
  const auto case_start = std::chrono::steady_clock::now();
  CaseRecord record;
  record.row = job.row;
  record.model_toml = job.model_toml;
  record.overrides_toml = job.overrides_toml;
  if (!job.rejection.empty()) {
    record.row.status = CaseStatus::InputRejected;
    record.row.message = job.rejection;
    record.run.status = RunStatus::InputRejected;
    record.run.message = job.rejection;
  } else {
    try {
      record.run = run_job(job_index);
      record.row.status = record.run.status;
      record.row.message = record.run.message;
      if (const std::string problem = findResultProblem(record.run); !problem.empty()) {
        record.run = RunResult();
        record.row.status = CaseStatus::Failed;
        record.row.message = "the run returned a malformed result: " + problem;
      }
    } catch (const std::exception& error) {
      record.run = RunResult();
      record.row.status = CaseStatus::Failed;
      record.row.message = error.what();
    } catch (...) {
      record.run = RunResult();
      record.row.status = CaseStatus::Failed;
      record.row.message = "threw an exception that is not a std::exception";
    }
  }
  if (finish_row && job.rejection.empty()) finish_row(job_index, record.run, record.row);
  // measured where the case ran (an MPI rank sends its series encoded, not its values)
  record.row.figures = calcCaseFigures(record.run, record.row.status == CaseStatus::Completed);
  record.row.wall_time_s = secondsSince(case_start);
  record.run.stats.wall_time_s = record.row.wall_time_s;
  return record;
}

RunSummary runCases(const std::vector<CaseJob>& jobs, const std::vector<std::size_t>& to_run,
                    const JobFunction& run_job, ResultsQueue& queue, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunSummary summary;
  summary.outcomes.resize(to_run.size());
  std::optional<ProgressReporter> own_progress;
  if (!options.progress_reporter) own_progress.emplace(to_run.size(), options.progress);
  ProgressReporter& progress =
      options.progress_reporter ? *options.progress_reporter : *own_progress;

  const auto run_one = [&](std::size_t slot) {
    const CaseJob& job = jobs[to_run[slot]];
    CaseOutcome& outcome = summary.outcomes[slot];
    outcome.id = job.row.id;
    outcome.label = job.row.label;
    // the file cannot take more, or Ctrl-C: leave it pending
    if (queue.failed() || interruptRequested()) return;
    progress.caseStarted();
    CaseRecord record = runCaseJob(job, to_run[slot], run_job, options.finish_row);
    outcome.status = record.row.status;
    outcome.message = record.row.message;
    outcome.wall_time_s = record.row.wall_time_s;
    progress.caseFinished(outcome.id, outcome.label, outcome.status, outcome.wall_time_s);
    queue.push(std::move(record));
  };

  // Rejected cases are recorded at once; the others run in parallel.
  std::vector<std::size_t> runnable;
  for (std::size_t slot = 0; slot < to_run.size(); ++slot) {
    if (jobs[to_run[slot]].rejection.empty()) {
      runnable.push_back(slot);
    } else {
      run_one(slot);
    }
  }
  tbb::task_arena arena(resolveThreadCount(options.threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, runnable.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t r = range.begin(); r != range.end(); ++r) run_one(runnable[r]);
        },
        tbb::simple_partitioner());
  });
  if (own_progress) own_progress->stop();
  summary.wall_time_s = secondsSince(start);
  return summary;
}

}  // namespace tkasim::study
