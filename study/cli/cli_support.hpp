// What the subcommands of `tkasim` share: exit codes, error reporting, default output paths.
//
// Exit codes: 0 success; 1 the work was done but some case (or the run) did not complete;
// 2 bad input or an error (message on stderr). CLI11's own usage errors keep CLI11's codes.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

constexpr int kExitCaseFailed = 1;
constexpr int kExitError = 2;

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

// The command line of this process (/proc/self/cmdline), for provenance.
std::string readCommandLine();

}  // namespace tkasim::study::cli
