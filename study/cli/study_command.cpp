#include "study/cli/study_command.hpp"

#include <cstdio>

#include "engine/common/input_error.hpp"
#include "study/analysis/study_analysis.hpp"
#include "study/cli/cli_support.hpp"
#include "study/distributed/mpi_study.hpp"
#include "study/runner/interrupt.hpp"
#include "study/runner/simulate_case.hpp"

namespace tkasim::study::cli {
namespace {

struct StudyCommandOptions {
  std::string study_file;
  std::string output;
  int threads = 0;
  bool dry_run = false;
  bool resume = false;
  bool rerun_failed = false;
  bool overwrite = false;
  bool large_output = false;
  double case_time_limit_s = 0;
  std::string shard;  // "I/N", or empty for the whole study
};

// A sampled study with outputs ends with the analysis its design supports (what `tkasim analyze
// FILE` does with its defaults), written into the file and printed. An analysis that cannot be
// made is a warning: the cases are in the file, and `tkasim analyze` can be run on it later.
void analyzeFinishedStudy(const std::filesystem::path& output) {
  try {
    const StudyAnalysis analysis = analyzeResultsFile(output, AnalysisOptions{});
    writeAnalysis(analysis);
    std::fputs(formatAnalysis(analysis).c_str(), stdout);
    std::fprintf(stderr, "analysis written to %s:/analysis (tkasim analyze for other options)\n",
                 output.c_str());
  } catch (const InputError& error) {
    std::fprintf(stderr, "warning: no analysis of %s: %s\n", output.c_str(), error.what());
  }
}

int runStudyCommand(const StudyCommandOptions& options, CaseSource& source,
                    const std::optional<Shard>& shard, const MpiJob* mpi);

// Under an MPI launcher (mpirun -np N), rank 0 runs the command and hands out the cases, and the
// other ranks run them (study/distributed/mpi_study.hpp); every rank resolves the whole study.
// On its own, the study is streamed: its cases are made and resolved a batch at a time
// (study_runner.hpp), and Ctrl-C is honoured from the moment the study file has been read.
// `--dry-run`: the count and the listing (every case of a small study, the first and last of a
// large one), made one case at a time: a study of 10^6 cases costs seconds, not its cases' models.
int runDryRun(const StudyCommandOptions& options) {
  const StudySpec spec = readStudyFile(options.study_file);
  const CaseListing listing = listStudyCases(spec);
  std::fputs(listing.text.c_str(), stdout);
  std::fflush(stdout);
  requireRunnableCaseCount(spec, listing.count);
  return listing.rejected > 0 ? kExitCaseFailed : 0;
}

int runStudyCommandOnRanks(const StudyCommandOptions& options) {
  std::optional<Shard> shard;
  if (!options.shard.empty()) shard = parseShard(options.shard, "--shard");
  if (options.dry_run) return runDryRun(options);
  StudySpec spec = readStudyFile(options.study_file);
  const std::unique_ptr<MpiJob> mpi = MpiJob::join();
  if (!mpi) {
    installInterruptHandler();
    StudyStream stream(std::move(spec));
    return runStudyCommand(options, stream, shard, nullptr);
  }
  return mpi->runOrAbort([&] {
    const ResolvedStudy study = resolveStudy(std::move(spec));
    if (mpi->isWriter()) {
      ResolvedCases source(study);
      return runStudyCommand(options, source, shard, mpi.get());
    }
    const CaseFunction run_case = makeSimulateFunction(options.case_time_limit_s);
    mpi->serveCases(makeStudyCases(study, run_case), options.threads);
    return 0;
  });
}

int runStudyCommand(const StudyCommandOptions& options, CaseSource& source,
                    const std::optional<Shard>& shard, const MpiJob* mpi) {
  const StudySpec& spec = source.study().spec;
  const bool resume = options.resume || options.rerun_failed;
  const std::filesystem::path output =
      prepareOutputFile(options.output, spec.name, resume, options.overwrite,
                        "complete it (cases already in it with the same hash are kept)");
  StudyOptions study_options;
  study_options.output = output;
  study_options.threads = options.threads;
  study_options.resume = resume;
  study_options.rerun_failed = options.rerun_failed;
  study_options.command_line = readCommandLine();
  study_options.shard = shard;
  study_options.check_cases = [&spec, &options](const std::vector<ResolvedCase>& cases) {
    requireModestOutput(cases, spec.source, options.large_output);
  };
  if (mpi) {
    study_options.executor = mpi->makeExecutor();
    study_options.batch_cases = SIZE_MAX;
  }
  const std::string ranks = mpi ? std::to_string(mpi->size()) + " MPI ranks x " : "";
  const std::string of_shard = shard ? " (shard " + toString(*shard) + ")" : "";
  installInterruptHandler();
  std::fprintf(stderr, "%s: %zu cases%s, %s%d threads, writing %s\n", spec.name.c_str(),
               source.size(), of_shard.c_str(), ranks.c_str(), resolveThreadCount(options.threads),
               output.c_str());
  const StudyReport report =
      runStudy(source, makeSimulateFunction(options.case_time_limit_s), study_options);
  if (report.interrupted) {
    if (report.wrote_file) {
      std::fputs(formatReport(report).c_str(), stdout);
      std::fprintf(stderr,
                   "tkasim: interrupted; the finished cases are kept in %s. Resume with:\n"
                   "  tkasim study %s -o %s --resume\n",
                   output.c_str(), options.study_file.c_str(), output.c_str());
    } else {
      std::fprintf(stderr,
                   "tkasim: interrupted before the first case ran; nothing was written. Start "
                   "again with:\n  tkasim study %s -o %s%s\n",
                   options.study_file.c_str(), output.c_str(), resume ? " --resume" : "");
    }
    return kExitInterrupted;
  }
  std::fputs(formatReport(report).c_str(), stdout);
  if (source.study().design && !spec.outputs.empty()) analyzeFinishedStudy(output);
  return report.allCompleted() ? 0 : kExitCaseFailed;
}

}  // namespace

void addStudyCommand(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "study", "Run every case of a sweep file in parallel into one HDF5 file (studies/README.md)");
  command->add_option("study", options->study_file, "study file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("-o,--output", options->output,
                      "results file (default: results/<study name>.h5)");
  addThreadsOption(command, options->threads,
                   "threads (of each rank under mpirun; default: all cores)");
  command->add_flag("--dry-run", options->dry_run,
                    "list every case with its parameters and the count; run nothing");
  command->add_flag(
      "--resume", options->resume,
      "complete an existing results file: keep its finished cases whose hash is unchanged");
  command->add_flag("--rerun-failed", options->rerun_failed,
                    "with --resume (implied): also rerun the cases that did not complete");
  command->add_flag("--overwrite", options->overwrite, "replace an existing results file");
  command->add_flag("--large-output", options->large_output,
                    "allow cases whose series exceed 512 MB each (duration x rate x channels)");
  command
      ->add_option("--case-time-limit", options->case_time_limit_s,
                   "wall-time limit of each case in seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--shard", options->shard,
                      "run only shard I of N (I/N, 1 <= I <= N): cases I-1, I-1+N, ... of the "
                      "expansion, for job arrays; merge the parts with `tkasim merge`");
  command->callback([options] { runCommand([&] { return runStudyCommandOnRanks(*options); }); });
}

}  // namespace tkasim::study::cli
