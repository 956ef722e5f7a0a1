// Runs cases in parallel and hands each finished case to the results queue.
//
// Each case is one TBB task in an arena of `threads` threads, and each simulation runs on the
// thread of its task; cases share nothing but read-only input, so results do not depend on the
// number of threads. A case that throws is recorded as `failed` with the exception's text and
// the others go on; a case whose model was rejected is recorded as `input_rejected` unrun.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "engine/sim/run_result.hpp"
#include "study/runner/progress.hpp"
#include "study/store/results_queue.hpp"

namespace tkasim::study {

// What the runner needs of a case: its row (id, label, hash, params; the status is set by the
// run), the texts stored with it, and whether it can run at all.
struct CaseJob {
  CaseRow row;
  std::string model_toml;
  std::string overrides_toml;
  std::string rejection;  // not empty: the model was rejected; recorded without running
};

// Runs case `job_index` of the job list.
using JobFunction = std::function<RunResult(std::size_t job_index)>;

// Completes the row of a case that has run, on the case's thread, before it is written: the
// study's outputs (study_runner.cpp). job_index as in JobFunction.
using RowFinisher = std::function<void(std::size_t job_index, const RunResult& run, CaseRow& row)>;

struct RunnerOptions {
  int threads = 0;  // 0: all cores
  ProgressMode progress = ProgressMode::Auto;
  RowFinisher finish_row;  // optional
  // A reporter shared by several runs (a study's batches); none: runCases makes its own.
  ProgressReporter* progress_reporter = nullptr;
};

struct CaseOutcome {
  std::string id;
  std::string label;
  CaseStatus status = CaseStatus::Pending;  // Pending: not run (the writer failed, or Ctrl-C)
  std::string message;
  double wall_time_s = 0.0;
};

struct RunSummary {
  std::vector<CaseOutcome> outcomes;  // one per job, in job order
  double wall_time_s = 0.0;
  std::size_t countWith(CaseStatus status) const;
  std::size_t countNotCompleted() const;  // finished but not completed (failures)
};

// Checks the shape of a result: every channel as long as the first, unique names that are
// HDF5 link names. Returns an empty string when it is fine, else what is wrong.
std::string findResultProblem(const RunResult& result);

// Runs one job on the calling thread and returns its record, ready for the queue: the run's
// series and status, `failed` with the exception's text when it throws or returns a malformed
// result, `input_rejected` unrun when its model was rejected; the row's wall time is measured.
// What every runner of cases does for one (runCases, the ranks of an MPI study).
// finish_row (optional) completes the row of a run that was not rejected (a sampled study's
// outputs), before its wall time is taken.
CaseRecord runCaseJob(const CaseJob& job, std::size_t job_index, const JobFunction& run_job,
                      const RowFinisher& finish_row = {});

// Runs the jobs listed in `to_run` (indices into jobs) and pushes each finished case to the
// queue. Returns when every case has finished (the queue may still be writing).
RunSummary runCases(const std::vector<CaseJob>& jobs, const std::vector<std::size_t>& to_run,
                    const JobFunction& run_job, ResultsQueue& queue, const RunnerOptions& options);

// Number of threads for a --threads value (0 or less: all cores).
int resolveThreadCount(int requested);

}  // namespace tkasim::study
