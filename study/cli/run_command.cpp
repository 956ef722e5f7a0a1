#include "study/cli/run_command.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/common/input_error.hpp"
#include "engine/common/toml_reader.hpp"
#include "study/cli/cli_support.hpp"
#include "study/runner/simulate_case.hpp"
#include "study/store/results_file.hpp"

namespace tkasim::study::cli {
namespace {

struct RunCommandOptions {
  std::string model;
  std::string output;
  double time_limit_s = 0;
  std::string solver;  // empty: the model's activity.solver
  bool overwrite = false;
  bool large_output = false;
};

// A study file given to `tkasim run` (it has [[axis]], [[case]], [[override]] or base_model):
// say so instead of reporting its keys as unknown model keys.
void refuseStudyFile(const std::string& model_path) {
  if (model_path.empty()) return;
  std::ifstream in(model_path);
  std::ostringstream text;
  text << in.rdbuf();
  toml::table table;
  try {
    table = parseTomlText(text.str(), model_path);
  } catch (const InputError&) {
    return;  // the model reader reports the syntax error
  }
  for (const char* key : {"axis", "case", "override", "base_model"}) {
    if (table.contains(key)) {
      throw InputError(std::string("this is a study file (it has '") + key +
                           "'), not a model file: run it with `tkasim study " + model_path + "`",
                       model_path);
    }
  }
}

// The temporary files of this run, removed by a signal that ends it (SIGINT, SIGTERM, SIGHUP).
char g_partial[4096];
char g_partial_journal[4096];

void removePartialAndDie(int signal_number) {
  unlink(g_partial);
  unlink(g_partial_journal);
  signal(signal_number, SIG_DFL);
  raise(signal_number);
}

void removeOnSignals(const std::filesystem::path& partial) {
  const std::string journal = journalPath(partial).string();
  if (journal.size() >= sizeof g_partial_journal) return;  // too long a path to keep
  std::strcpy(g_partial, partial.c_str());
  std::strcpy(g_partial_journal, journal.c_str());
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP})
    signal(signal_number, removePartialAndDie);
}

// Removes <output>.partial-<pid> (and its journal) left by runs that were killed (SIGKILL, a
// crash): those whose process no longer exists.
void removeStalePartials(const std::filesystem::path& output) {
  const std::filesystem::path folder = output.parent_path().empty() ? "." : output.parent_path();
  const std::string prefix = output.filename().string() + ".partial-";
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string pid_text = name.substr(prefix.size());
    const std::string journal_suffix = ".journal";
    if (pid_text.size() > journal_suffix.size() &&
        pid_text.compare(pid_text.size() - journal_suffix.size(), journal_suffix.size(),
                         journal_suffix) == 0) {
      pid_text.resize(pid_text.size() - journal_suffix.size());
    }
    if (pid_text.empty() || pid_text.size() > 9 ||
        pid_text.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove(entry.path(), error);
  }
}

// Refuses an output that exists unless --overwrite, and one that is not a regular file at all
// (a device, a fifo, a folder): the run is renamed onto its name, which would replace it.
void requireReplaceableOutput(const std::filesystem::path& output, bool overwrite) {
  struct stat info {};
  if (lstat(output.c_str(), &info) != 0) return;  // does not exist
  if (!S_ISREG(info.st_mode)) {
    throw InputError(output.string() +
                     " exists and is not a regular file (a device, fifo, folder or link): "
                     "tkasim run writes a results file under a new name and renames it, which "
                     "would replace it; give another output file");
  }
  if (!overwrite) {
    throw InputError(output.string() + " exists: pass --overwrite to replace it");
  }
}

int runModel(const RunCommandOptions& options) {
  // Everything about the input is checked before a file exists.
  refuseStudyFile(options.model);
  StudySpec spec = makeSingleModelStudy(options.model);
  if (!options.solver.empty()) {  // --solver overrides the model's activity.solver
    const std::string solver = options.solver == "quasi-static" ? "quasi_static" : options.solver;
    spec.model["activity.solver"] =
        Setting{"activity.solver", std::make_shared<toml::value<std::string>>(solver), 0, 0};
  }
  const ResolvedStudy study = resolveStudy(spec);
  requireModestOutput(study.cases, study.spec.source, options.large_output);
  const std::filesystem::path output = options.output.empty()
                                           ? makeDefaultOutput(study.spec.name)
                                           : std::filesystem::path(options.output);
  requireReplaceableOutput(output, options.overwrite);
  createParentFolder(output);
  removeStalePartials(output);
  // Written under a temporary name and renamed at the end: no half file under the real name.
  std::filesystem::path partial = output;
  partial += ".partial-" + std::to_string(getpid());
  removeOnSignals(partial);
  StudyOptions study_options;
  study_options.output = partial;
  study_options.kind = "run";
  study_options.threads = 1;
  // One case: a live line on a terminal, no per-case log line otherwise (the summary says it).
  study_options.progress = isatty(STDERR_FILENO) ? ProgressMode::Live : ProgressMode::Silent;
  study_options.command_line = readCommandLine();
  StudyReport report;
  try {
    report = runStudy(study, makeSimulateFunction(options.time_limit_s), study_options);
    std::filesystem::rename(partial, output);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  const CaseOutcome& outcome = report.summary.outcomes.at(0);
  std::printf("%s: %s in %s, written to %s\n", study.spec.name.c_str(),
              std::string(toString(outcome.status)).c_str(),
              formatDuration(outcome.wall_time_s).c_str(), output.c_str());
  if (outcome.status != CaseStatus::Completed) {
    std::fprintf(stderr, "tkasim: the run did not complete: %s: %s\n",
                 std::string(toString(outcome.status)).c_str(), outcome.message.c_str());
    return kExitCaseFailed;
  }
  return 0;
}

}  // namespace

void addRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "run", "Simulate one model (the built-in default design without MODEL) into an HDF5 file");
  command
      ->add_option("model", options->model,
                   "model file (TOML); only what differs from `tkasim defaults`")
      ->check(CLI::ExistingFile);
  command->add_option("-o,--output", options->output,
                      "results file (default: results/<model file stem, or 'default'>.h5)");
  command->add_flag("--overwrite", options->overwrite, "replace an existing results file");
  command->add_flag("--large-output", options->large_output,
                    "allow a run whose series exceed 512 MB (duration x sample rate x channels)");
  command
      ->add_option("--time-limit", options->time_limit_s,
                   "wall-time limit of the run in seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--solver", options->solver,
                   "dynamic or quasi-static (static equilibrium at each output flexion); default: "
                   "the model's activity.solver")
      ->check(CLI::IsMember({"dynamic", "quasi-static", "quasi_static"}));
  command->callback([options] { runCommand([&] { return runModel(*options); }); });
}

}  // namespace tkasim::study::cli
