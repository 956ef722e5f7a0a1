// Runs a study into its results file: creates the file (or, with resume, completes an existing
// one), runs the cases in parallel through the single writer, and reports.
//
// Batches: the cases are resolved and run a batch at a time (StudyOptions::batch_cases, in
// expansion order), so that a study of 10^6 cases holds one batch of resolved models (~21 KB a
// case) and its rows (~0.4 KB a case), and its first cases start at once. First every case's row
// is made without resolving its model (CaseSource::peek: id, label, the values its overrides
// set) and /cases is written with them all pending; then each batch is resolved, its rows are
// rewritten with their hashes and resolved values, and it runs; the next batch starts when
// every case of this one is stored. A case's model, hash and series do not depend on the batch
// size, so the file of a study run to its end is the same for every batch size, and a stopped
// study's file lists the cases of the batches not reached with an empty hash.
// Ctrl-C (interrupt.hpp) is honoured in every phase: while the rows are made nothing is written;
// later no case of the running batch starts, no batch follows, and the finished ones are kept.
//
// Resume: a case of the study is kept from the existing file when the file holds a complete
// /runs/<id> group with the same hash that completed (or, without rerun_failed, that finished
// in any other way); every other case runs again. Groups the study does not keep are removed.
// A file whose stored model text is not TOML (written by a tkasim before model text escaped its
// strings, so that its hashes were made of that text) is refused rather than run again.
//
// Shard (options.shard): only the shard's cases run; the file lists every case (the others
// pending) and carries the shard attributes; the report counts the shard's cases only. A file is
// completed only by a run of the same shard.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "engine/model/model_config.hpp"
#include "study/distributed/shard.hpp"
#include "study/runner/case_runner.hpp"
#include "study/sweep/resolved_study.hpp"

namespace tkasim::study {

// Runs one case's model: tkasim::simulate by default (simulate_case.hpp), analytic systems in
// tests.
using CaseFunction = std::function<RunResult(const ModelConfig&)>;

// Runs the cases `to_run` (indices into jobs) and pushes each finished one to the queue, as
// runCases does (the default); an MPI study hands them out to its ranks instead
// (study/distributed/mpi_study.hpp).
using CaseExecutor = std::function<RunSummary(
    const std::vector<CaseJob>& jobs, const std::vector<std::size_t>& to_run,
    const JobFunction& run_job, ResultsQueue& queue, const RunnerOptions& options)>;

struct StudyOptions {
  std::filesystem::path output;
  std::string kind = "study";  // the file's `kind` attribute
  int threads = 0;             // 0: all cores
  bool resume = false;         // complete an existing file
  bool rerun_failed = false;   // with resume: also rerun cases that finished without completing
  ProgressMode progress = ProgressMode::Auto;
  std::string command_line;    // stored as provenance
  std::optional<Shard> shard;  // run only this shard's cases (study/distributed/shard.hpp)
  CaseExecutor executor;       // empty: runCases
  // Cases resolved and run at a time: 0 for kBatchCasesPerThread per thread (at least
  // kMinBatchCases), SIZE_MAX for all at once (an MPI study: its ranks resolve every case).
  std::size_t batch_cases = 0;
  // Called on each batch of resolved cases before anything of it is written or run (the
  // command line's bound on a case's output); throws to stop the study.
  std::function<void(const std::vector<ResolvedCase>&)> check_cases;
};

// A batch keeps every thread busy but for its last cases (at most one case per thread idles
// while they finish): 32 cases a thread lose less than 1/32 of the wall time to that.
constexpr std::size_t kBatchCasesPerThread = 32;
constexpr std::size_t kMinBatchCases = 64;
std::size_t resolveBatchSize(const StudyOptions& options);

struct StudyReport {
  std::size_t case_count = 0;         // cases of the study (of the shard)
  std::size_t kept_count = 0;         // kept from the existing file (resume)
  RunSummary summary;                 // the cases that ran
  std::vector<CaseOutcome> failures;  // every case of the file that did not complete, in order
  std::vector<CaseOutcome> warnings;  // completed cases whose message is a warning
  bool interrupted = false;           // Ctrl-C stopped it (interrupt.hpp); pending cases remain
  bool wrote_file = false;            // the file was created or opened (not before the first batch)
  bool allCompleted() const { return failures.empty(); }
};

// A study resolved whole as the runner takes its cases, and the function that runs case i of
// them (run_case on its model): what every rank of an MPI study builds (rank 0's runStudy hands
// out the same jobs, in one batch).
struct StudyCases {
  std::vector<CaseJob> jobs;
  JobFunction run_job;     // refers to the study and run_case, which must outlive it
  RowFinisher finish_row;  // a sampled study's [[output]] values on the row (refers to the study)
};
StudyCases makeStudyCases(const ResolvedStudy& study, const CaseFunction& run_case);

// Runs the study of `source` (a StudyStream for `tkasim study`).
StudyReport runStudy(CaseSource& source, const CaseFunction& run_case, const StudyOptions& options);
// The same for a study resolved whole.
StudyReport runStudy(const ResolvedStudy& study, const CaseFunction& run_case,
                     const StudyOptions& options);

// Throws InputError naming the file and the case when a complete case of the file holds a model
// text that does not parse as TOML: --resume cannot compare its hash (see above).
void requireReadableModelTexts(const ResultsContents& contents, const std::filesystem::path& file);

// The end-of-study summary: counts, wall time, and every failure with its reason.
std::string formatReport(const StudyReport& report);

}  // namespace tkasim::study
