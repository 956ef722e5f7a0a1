// Running the built `tkasim` (or a launcher such as mpirun) from a test: a child process in a
// folder with its stdout and stderr in files there, waited for with a time limit.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study/store/results_file.hpp"

namespace tkasim::study::testing {

struct Process {
  pid_t pid = -1;
  std::filesystem::path out, err;
};

// Starts `command` (its first word a program, looked up on PATH) in folder dir; stdout and
// stderr go to dir/<log_name>.out and .err.
inline Process startProcess(const std::vector<std::string>& command,
                            const std::filesystem::path& dir, const std::string& log_name) {
  Process process{-1, dir / (log_name + ".out"), dir / (log_name + ".err")};
  std::vector<std::string> argv_strings = command;
  std::vector<char*> argv;
  for (std::string& arg : argv_strings) argv.push_back(arg.data());
  argv.push_back(nullptr);
  process.pid = fork();
  if (process.pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    if (!std::freopen(process.out.c_str(), "w", stdout)) _exit(127);
    if (!std::freopen(process.err.c_str(), "w", stderr)) _exit(127);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return process;
}

// Starts the built tkasim with args.
inline Process startTkasim(const std::vector<std::string>& args, const std::filesystem::path& dir,
                           const std::string& log_name) {
  std::vector<std::string> command = {TKASIM_EXECUTABLE};
  command.insert(command.end(), args.begin(), args.end());
  return startProcess(command, dir, log_name);
}

constexpr int kTimedOut = -1000;

// The wall-time limits of these tests are made for the optimised build on a loaded machine; a
// slower build multiplies them by TKASIM_TEST_TIME_SCALE (a number >= 1; `scripts/test
// --sanitize` sets 6: the sanitizers slow a simulation 3-5 times, more on a loaded machine). The
// limits only catch a hang, so a longer one weakens no assertion.
inline double readTestTimeScale() {
  const char* text = std::getenv("TKASIM_TEST_TIME_SCALE");
  const double scale = text ? std::atof(text) : 1.0;
  return scale >= 1.0 ? scale : 1.0;
}

// `limit` times TKASIM_TEST_TIME_SCALE.
inline std::chrono::steady_clock::duration scaleTestTime(
    std::chrono::steady_clock::duration limit) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(limit *
                                                                         readTestTimeScale());
}

// Exit code, -signal when killed, or kTimedOut (after killing it) when the process runs longer
// than the limit (scaled by scaleTestTime): a hung simulation fails the test instead of
// stalling it.
inline int waitFor(const Process& process, std::chrono::seconds limit = std::chrono::seconds(240)) {
  const auto deadline = std::chrono::steady_clock::now() + scaleTestTime(limit);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(process.pid, &status, WNOHANG);
    if (done == process.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    if (done < 0) return kTimedOut;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(process.pid, SIGKILL);
      waitpid(process.pid, &status, 0);
      return kTimedOut;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Outcome {
  int exit_code;
  std::string out, err;
};

inline Outcome runProcess(const std::vector<std::string>& command, const std::filesystem::path& dir,
                          const std::string& log_name) {
  const Process process = startProcess(command, dir, log_name);
  const int code = waitFor(process);
  return {code, readText(process.out), readText(process.err)};
}

inline Outcome runTkasim(const std::vector<std::string>& args, const std::filesystem::path& dir,
                         const std::string& log_name = "tkasim") {
  std::vector<std::string> command = {TKASIM_EXECUTABLE};
  command.insert(command.end(), args.begin(), args.end());
  return runProcess(command, dir, log_name);
}

inline std::size_t countComplete(const ResultsContents& contents) {
  std::size_t count = 0;
  for (const auto& [id, stored] : contents.cases) count += stored.complete ? 1 : 0;
  return count;
}

}  // namespace tkasim::study::testing
