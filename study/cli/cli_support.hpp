// What the subcommands of `tkasim` share: exit codes, error reporting, default output paths.
//
// Exit codes: 0 success; 1 the work was done but some case (or the run) did not complete;
// 2 bad input, a usage error (CLI11's too) or an error (message on stderr); 130 stopped by
// SIGINT (Ctrl-C).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "study/sweep/resolved_study.hpp"

namespace tkasim::study::cli {

constexpr int kExitCaseFailed = 1;
constexpr int kExitError = 2;
constexpr int kExitInterrupted = 130;

// Most worker threads a command accepts (--threads); each TBB thread reserves its stack.
constexpr int kMaxThreads = 1024;
// Adds --threads N (1..kMaxThreads; absent: all cores) with a readable range message.
CLI::Option* addThreadsOption(CLI::App* command, int& threads, const std::string& description);

// Runs a subcommand's body: an InputError or any other exception becomes "tkasim: error: ..."
// on stderr and exit code 2; a non-zero return becomes that exit code (via CLI::RuntimeError).
void runCommand(const std::function<int()>& body);

// results/<name>.h5 (relative to the working directory), creating results/ when needed.
std::filesystem::path makeDefaultOutput(const std::string& name);
// Creates the folder of an output file when it does not exist.
void createParentFolder(const std::filesystem::path& output);
// The results file of a command: `given`, or results/<name>.h5 when empty; refuses an existing
// file unless the command continues it (--resume) or --overwrite is set ("<file> exists: pass
// --resume to <resume_effect>, or --overwrite to start afresh"); creates its folder.
std::filesystem::path prepareOutputFile(const std::string& given, const std::string& name,
                                        bool continuing, bool overwrite,
                                        const std::string& resume_effect);

// Largest output of one case a command writes without --large-output: samples x channels x
// 8 bytes of float64, held in memory while the case runs (the default bend: about 3 MB).
constexpr double kMaxCaseOutputBytes = 512e6;
// Throws InputError naming the case when a case's output, (settle_s + duration_s) x
// output.sample_rate_Hz samples of every channel its model writes, exceeds kMaxCaseOutputBytes
// and `allowed` (--large-output) is not set; `source` is the study file. `tkasim study` checks
// each batch of cases as it is resolved (study_runner.hpp).
void requireModestOutput(const std::vector<ResolvedCase>& cases, const std::string& source,
                         bool allowed);

// The command line of this process (/proc/self/cmdline), for provenance.
std::string readCommandLine();

}  // namespace tkasim::study::cli
