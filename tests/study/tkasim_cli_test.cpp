// The `tkasim` program as a user runs it: exit codes, messages, no half files, dry runs, and a
// study killed with SIGKILL in the middle that --resume completes to the uninterrupted result.
// These tests run real simulations (short activities) through the built binary.
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "engine/model/model_config.hpp"
#include "study_test_util.hpp"
#include "tkasim_process.hpp"

namespace tkasim::study {
namespace {

// tkasim holds an HDF5 lock on the file it writes; this test reads such files while it runs.
const bool kNoFileLocking = [] { return setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1) == 0; }();

using testing::countComplete;
using testing::kTimedOut;
using testing::Outcome;
using testing::Process;
using testing::readText;
using testing::runTkasim;
using testing::startTkasim;
using testing::waitFor;

// A short deep knee bend, so that each case takes about a second.
constexpr const char* kTinyStudy = R"(
name = "tiny"
[activity]
duration_s = 3
[[axis]]
key = "design.insert.tilt_deg"
values = [0, 1, 2, 3, 4, 5, 6, 7]
)";

TEST(TkasimCliTest, RunRejectsABadModelWithoutWritingAFile) {
  const auto dir = testing::makeScratchDir("cli_bad_model");
  std::ofstream(dir / "bad.toml") << "[design.insert]\n\ntilt_deg = 99\n";
  const Outcome outcome = runTkasim({"run", "bad.toml", "-o", "out/bad.h5"}, dir);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.err.find("bad.toml:3: key 'design.insert.tilt_deg'"), std::string::npos)
      << outcome.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a folder or file was written";
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

TEST(TkasimCliTest, RunWritesAStudyOfOneCase) {
  const auto dir = testing::makeScratchDir("cli_run");
  std::ofstream(dir / "short.toml") << "[activity]\nduration_s = 3.0\n";
  const Outcome outcome = runTkasim({"run", "short.toml"}, dir);
  ASSERT_TRUE(std::filesystem::exists(dir / "results" / "short.h5")) << outcome.err;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "results")) {
    EXPECT_EQ(entry.path().filename(), "short.h5") << "a temporary file was left";
  }
  const ResultsContents contents = readResultsFile(dir / "results" / "short.h5");
  EXPECT_EQ(contents.info.kind, "run");
  EXPECT_EQ(contents.info.name, "short");
  EXPECT_FALSE(contents.info.finished_utc.empty());
  EXPECT_EQ(contents.provenance.input_toml, "[activity]\nduration_s = 3.0\n");
  ASSERT_EQ(contents.rows.size(), 1u);
  EXPECT_EQ(contents.rows[0].id, "c0000");
  ASSERT_TRUE(contents.cases.at("c0000").complete);
  const CaseStatus status = contents.rows[0].status;
  EXPECT_EQ(outcome.exit_code, status == CaseStatus::Completed ? 0 : 1)
      << toString(status) << ": " << contents.rows[0].message;
  const ModelConfig config =
      parseModelText(contents.cases.at("c0000").record.model_toml, "model_toml");
  EXPECT_EQ(config.activity.duration_s, 3.0);
}

constexpr const char* kQuickRun =
    "[activity]\nduration_s = 0.3\nsettle_s = 0.1\nend_flexion_deg = 10\n";

// Issue 18: run -o refuses to replace a file without --overwrite, and never renames over a
// file that is not regular (it replaced /dev/null with a regular file).
TEST(TkasimCliTest, RunReplacesOnlyRegularFilesAndOnlyWithOverwrite) {
  const auto dir = testing::makeScratchDir("cli_run_output");
  std::ofstream(dir / "quick.toml") << kQuickRun;
  std::ofstream(dir / "existing.h5") << "precious";
  const Outcome refused = runTkasim({"run", "quick.toml", "-o", "existing.h5"}, dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--overwrite"), std::string::npos) << refused.err;
  EXPECT_EQ(readText(dir / "existing.h5"), "precious");
  const Outcome replaced =
      runTkasim({"run", "quick.toml", "-o", "existing.h5", "--overwrite"}, dir);
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_EQ(readResultsFile(dir / "existing.h5").info.kind, "run");

  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
  ASSERT_EQ(mknod((dir / "null").c_str(), S_IFCHR | 0600, makedev(1, 3)), 0)
      << "the test makes its own device node (as root, which scripts/test runs as)";
  for (const char* special : {"fifo", "null"}) {
    const Outcome outcome = runTkasim({"run", "quick.toml", "-o", special, "--overwrite"}, dir);
    EXPECT_EQ(outcome.exit_code, 2) << special;
    EXPECT_NE(outcome.err.find("not a regular file"), std::string::npos) << outcome.err;
  }
  struct stat info {};
  ASSERT_EQ(lstat((dir / "fifo").c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  ASSERT_EQ(lstat((dir / "null").c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

// Issue 19 item 7: a partial file of a killed run is removed by the next run; one ended by
// SIGTERM removes its own.
TEST(TkasimCliTest, RunLeavesNoPartialFiles) {
  const auto dir = testing::makeScratchDir("cli_run_partial");
  std::ofstream(dir / "quick.toml") << kQuickRun;
  pid_t dead = 999999;
  while (kill(dead, 0) == 0 || errno != ESRCH) --dead;
  const std::string stale = "out.h5.partial-" + std::to_string(dead);
  std::ofstream(dir / stale) << "left by SIGKILL";
  std::ofstream(dir / (stale + ".journal")) << "left by SIGKILL";
  const Outcome outcome = runTkasim({"run", "quick.toml", "-o", "out.h5"}, dir);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_FALSE(std::filesystem::exists(dir / stale));
  EXPECT_FALSE(std::filesystem::exists(dir / (stale + ".journal")));

  std::ofstream(dir / "long.toml") << "[activity]\nduration_s = 30\n";
  const Process process = startTkasim({"run", "long.toml", "-o", "long.h5"}, dir, "long");
  const std::string partial = "long.h5.partial-" + std::to_string(process.pid);
  for (int i = 0; i < 2000 && !std::filesystem::exists(dir / partial); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(std::filesystem::exists(dir / partial));
  kill(process.pid, SIGTERM);
  EXPECT_EQ(waitFor(process), -SIGTERM);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find("long.h5"), std::string::npos)
        << entry.path() << " was left";
  }
}

// Issues 18 and 19 item 7: usage and input errors exit 2 with readable messages.
TEST(TkasimCliTest, UsageErrorsExitWithTwoAndSayWhatIsWrong) {
  const auto dir = testing::makeScratchDir("cli_usage");
  std::ofstream(dir / "tiny.toml") << kTinyStudy;
  std::ofstream(dir / "mesh.stl") << "solid x\nendsolid x\n";
  const struct {
    std::vector<std::string> args;
    std::string says;
  } cases[] = {
      {{"study", "tiny.toml", "--threads", "0"}, "not in range 1 to 1024"},
      {{"study", "tiny.toml", "--threads", "65537"}, "not in range 1 to 1024"},
      {{"run", "missing.toml"}, "missing.toml"},
      {{"run", "--no-such-option"}, "--no-such-option"},
      {{"run", "tiny.toml"}, "this is a study file"},
      {{"geometry", "cloud", "mesh.stl", "--name", "femur.x", "-o", "mesh.stl"}, "input"},
      {{"run", "big.toml"}, "--large-output"},
  };
  std::ofstream(dir / "big.toml") << "[activity]\nduration_s = 100\n[output]\nsample_rate_Hz = "
                                     "10000\n";
  for (const auto& c : cases) {
    const Outcome outcome = runTkasim(c.args, dir);
    EXPECT_EQ(outcome.exit_code, 2) << c.args[0] << " " << c.args[1] << "\n" << outcome.err;
    EXPECT_NE(outcome.err.find(c.says), std::string::npos) << outcome.err;
  }
  EXPECT_EQ(readText(dir / "mesh.stl"), "solid x\nendsolid x\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

TEST(TkasimCliTest, DefaultsPrintsAModelFileThatReadsBackAsTheDefaults) {
  const auto dir = testing::makeScratchDir("cli_defaults");
  const Outcome outcome = runTkasim({"defaults"}, dir);
  EXPECT_EQ(outcome.exit_code, 0);
  EXPECT_EQ(outcome.out, formatModelToml(defaultModelConfig(), true));
  const ModelConfig parsed = parseModelText(outcome.out, "tkasim defaults");
  EXPECT_EQ(formatModelToml(parsed, false), formatModelToml(defaultModelConfig(), false));
}

TEST(TkasimCliTest, StudyDryRunListsTheCasesAndWritesNothing) {
  const auto dir = testing::makeScratchDir("cli_dry_run");
  std::ofstream(dir / "tiny.toml") << kTinyStudy;
  const Outcome outcome = runTkasim({"study", "tiny.toml", "--dry-run"}, dir);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_NE(outcome.out.find("c0007"), std::string::npos) << outcome.out;
  EXPECT_NE(outcome.out.find("design.insert.tilt_deg = 7"), std::string::npos) << outcome.out;
  EXPECT_NE(outcome.out.find("\n8 cases\n"), std::string::npos) << outcome.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

TEST(TkasimCliTest, StudyErrorsExitWithTwo) {
  const auto dir = testing::makeScratchDir("cli_study_errors");
  std::ofstream(dir / "bad.toml")
      << "[[axis]]\nkey = \"design.insert.tilt_deg\"\nvalues = [0, 70]\n";
  const Outcome bad = runTkasim({"study", "bad.toml"}, dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.toml:3: key 'design.insert.tilt_deg'"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));

  std::ofstream(dir / "tiny.toml") << kTinyStudy;
  std::ofstream(dir / "existing.h5") << "precious";
  const Outcome existing = runTkasim({"study", "tiny.toml", "-o", "existing.h5"}, dir);
  EXPECT_EQ(existing.exit_code, 2);
  EXPECT_NE(existing.err.find("--resume"), std::string::npos) << existing.err;
  EXPECT_EQ(readText(dir / "existing.h5"), "precious");
}

TEST(TkasimCliTest, KilledStudyResumesToTheUninterruptedResult) {
  ASSERT_TRUE(kNoFileLocking);
  const auto dir = testing::makeScratchDir("cli_kill_resume");
  std::ofstream(dir / "tiny.toml") << kTinyStudy;

  const Outcome reference =
      runTkasim({"study", "tiny.toml", "-o", "reference.h5", "--threads", "1"}, dir, "reference");
  ASSERT_NE(reference.exit_code, kTimedOut) << "the tiny study took longer than 4 minutes";
  ASSERT_TRUE(reference.exit_code == 0 || reference.exit_code == 1) << reference.err;
  const ResultsContents expected = readResultsFile(dir / "reference.h5");
  ASSERT_EQ(countComplete(expected), 8u);

  // Kill the second run as soon as its file holds a finished case.
  const Process killed =
      startTkasim({"study", "tiny.toml", "-o", "killed.h5", "--threads", "2"}, dir, "killed");
  const auto deadline =
      std::chrono::steady_clock::now() + testing::scaleTestTime(std::chrono::minutes(4));
  std::size_t complete_before_kill = 0;
  int status = 0;
  bool ended_early = false;
  while (complete_before_kill == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (waitpid(killed.pid, &status, WNOHANG) == killed.pid) {
      ended_early = true;
      break;
    }
    if (!std::filesystem::exists(dir / "killed.h5")) continue;
    try {
      complete_before_kill = countComplete(readResultsFile(dir / "killed.h5", false));
    } catch (const std::exception&) {
      // read while the writer was in the middle of a write: try again
    }
  }
  ASSERT_FALSE(ended_early) << "the study ended before it could be killed: "
                            << readText(killed.err);
  ASSERT_EQ(kill(killed.pid, SIGKILL), 0);
  ASSERT_EQ(waitFor(killed), -SIGKILL);
  ASSERT_GT(complete_before_kill, 0u) << "no case finished within 4 minutes";

  // A valid file with the finished cases, equal to those of the uninterrupted run.
  const ResultsContents interrupted = readResultsFile(dir / "killed.h5");
  EXPECT_TRUE(interrupted.info.finished_utc.empty());
  const std::size_t complete = countComplete(interrupted);
  EXPECT_GE(complete, complete_before_kill);
  EXPECT_LT(complete, 8u) << "every case had finished: the kill came too late to test anything";
  for (const auto& [id, stored] : interrupted.cases) {
    if (!stored.complete) continue;
    const StoredCase& reference_case = expected.cases.at(id);
    EXPECT_EQ(stored.record.row.hash, reference_case.record.row.hash) << id;
    EXPECT_EQ(stored.record.row.status, reference_case.record.row.status) << id;
    testing::expectSameChannels(stored.record.run, reference_case.record.run, id);
  }

  const Outcome resumed = runTkasim(
      {"study", "tiny.toml", "-o", "killed.h5", "--resume", "--threads", "1"}, dir, "resumed");
  EXPECT_EQ(resumed.exit_code, reference.exit_code) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(complete) + " kept from the existing file"),
            std::string::npos)
      << resumed.out;
  const ResultsContents completed = readResultsFile(dir / "killed.h5");
  EXPECT_FALSE(completed.info.finished_utc.empty());
  testing::expectSameStudy(expected, completed);
}

// 10^6 cases (1000 x 1000) of short bends, as `tkasim study` streams them (study_runner.hpp).
std::string makeMillionCaseStudy() {
  return "name = \"million\"\n[activity]\nduration_s = 1.5\n[[axis]]\n"
         "key = \"design.insert.tilt_deg\"\nrange = { start = 0, stop = 9.99, step = 0.01 }\n"
         "[[axis]]\nkey = \"design.insert.pivot_ml_mm\"\n"
         "range = { start = -4.995, stop = 4.995, step = 0.01 }\n";
}

// The peak resident memory of a running process (VmHWM of /proc/PID/status), in bytes.
double readPeakMemory(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024;
  }
  return -1;
}

// Waits (scaled by TKASIM_TEST_TIME_SCALE) until `done` or the process ends; false if it ended
// or the time ran out.
template <class Done>
bool waitWhileRunning(const Process& process, std::chrono::seconds limit, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + testing::scaleTestTime(limit);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    int status = 0;
    if (waitpid(process.pid, &status, WNOHANG) == process.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Issue 19: a study of 10^6 cases starts its first cases without resolving the others (one
// batch of models, ~21 KB each, not 21 GB of them), and Ctrl-C then stops it with exit code 130
// and the command that resumes it; the file lists every case.
TEST(TkasimCliTest, MillionCaseStudyStartsInBoundedMemoryAndStopsOnCtrlC) {
  ASSERT_TRUE(kNoFileLocking);
  const auto dir = testing::makeScratchDir("cli_million");
  std::ofstream(dir / "million.toml") << makeMillionCaseStudy();
  const Process process =
      startTkasim({"study", "million.toml", "-o", "million.h5", "--threads", "1"}, dir, "million");
  // The progress line of the first stored case (reading the 10^6 rows of a file being written
  // would take longer than a case).
  const bool started = waitWhileRunning(process, std::chrono::minutes(4), [&] {
    return readText(process.err).find("[1/1000000] c0000") != std::string::npos;
  });
  const double peak_bytes = readPeakMemory(process.pid);
  kill(process.pid, SIGINT);
  const int code = waitFor(process);
  ASSERT_TRUE(started) << readText(process.err);
  EXPECT_EQ(code, 130) << readText(process.err);
  // The 10^6 rows of /cases (~0.4 KB each as the runner holds them; 0.41 GB in all, measured in
  // the optimised build) and one batch of models, not the 21 GB of every model; ASan adds its own.
  EXPECT_GT(peak_bytes, 0);
  EXPECT_LT(peak_bytes, 2.5e9) << "peak resident memory when the first case was stored";
  const std::string err = readText(process.err);
  EXPECT_NE(err.find("million: 1000000 cases"), std::string::npos) << err;
  EXPECT_NE(err.find("tkasim study million.toml -o million.h5 --resume"), std::string::npos) << err;
  const ResultsContents contents = readResultsFile(dir / "million.h5", false);
  EXPECT_EQ(contents.rows.size(), 1000000u);
  EXPECT_GE(countComplete(contents), 1u);
  EXPECT_EQ(contents.rows.back().id, "c999999");
}

// Ctrl-C while the 10^6 cases are still being made (before any file exists): exit code 130 at
// once, nothing written.
TEST(TkasimCliTest, CtrlCWhileAMillionCasesAreMadeWritesNothing) {
  const auto dir = testing::makeScratchDir("cli_million_expansion");
  std::ofstream(dir / "million.toml") << makeMillionCaseStudy();
  const Process process =
      startTkasim({"study", "million.toml", "-o", "million.h5"}, dir, "expansion");
  // The count is printed once the handler is installed, before the cases are made.
  const bool counted = waitWhileRunning(process, std::chrono::minutes(1), [&] {
    return readText(process.err).find("1000000 cases") != std::string::npos;
  });
  kill(process.pid, SIGINT);
  const int code = waitFor(process, std::chrono::seconds(60));
  ASSERT_TRUE(counted) << readText(process.err);
  EXPECT_EQ(code, 130) << readText(process.err);
  EXPECT_NE(readText(process.err).find("nothing was written"), std::string::npos)
      << readText(process.err);
  EXPECT_FALSE(std::filesystem::exists(dir / "million.h5"));
}

}  // namespace
}  // namespace tkasim::study
