// Studies beyond one process as a user runs them, with the built `tkasim` on a 12-case study of
// real simulations, each compared with the file of a single-process run (every series
// bit-identical, /cases identical apart from times): three shards merged by `tkasim merge`, a
// mismatched merge refused, and, in a build with MPI, `mpirun -np 2` and `-np 3
// --oversubscribe`, a job killed with SIGKILL midway that --resume without MPI completes, an
// MPI --resume of a single-process file, and a sampled study (a Morris design with [[output]]s)
// whose /analysis tables equal the single-process file's.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include <gtest/gtest.h>

#include "study/distributed/shard.hpp"
#include "study/store/hdf5_table.hpp"
#include "study/store/hdf5_util.hpp"
#include "study_test_util.hpp"
#include "tkasim_process.hpp"

namespace tkasim::study {
namespace {

using testing::Outcome;
using testing::runProcess;
using testing::runTkasim;

// Open MPI refuses to run as root without these; HDF5 locks are off for reading running files.
const bool kEnvironment = [] {
  return setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1) == 0 &&
         setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1) == 0 &&
         setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1) == 0;
}();

// A short deep knee bend on a 4 x 3 grid: 12 cases of a fraction of a second each.
constexpr const char* kStudy = R"(
name = "spread"
[activity]
duration_s = 1.5
[[axis]]
key = "design.insert.tilt_deg"
values = [0, 2, 4, 6]
[[axis]]
key = "design.insert.pivot_ml_mm"
values = [-4, 0, 4]
)";

class DistributedCliTest : public ::testing::Test {
 protected:
  // The study and its single-process file, made once for every test of the suite.
  static void SetUpTestSuite() {
    ASSERT_TRUE(kEnvironment);
    dir_ = new std::filesystem::path(testing::makeScratchDir("distributed_cli"));
    std::ofstream(*dir_ / "spread.toml") << kStudy;
    const Outcome single =
        runTkasim({"study", "spread.toml", "-o", "single.h5", "--threads", "2"}, *dir_, "single");
    ASSERT_EQ(single.exit_code, 0) << single.err;
    reference_ = new ResultsContents(readResultsFile(*dir_ / "single.h5"));
    ASSERT_EQ(reference_->rows.size(), 12u);
    ASSERT_EQ(testing::countComplete(*reference_), 12u);
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete dir_;
  }

  // A folder of the test's own with the study file in it.
  static std::filesystem::path makeDir(const std::string& name) {
    const std::filesystem::path dir = *dir_ / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(*dir_ / "spread.toml", dir / "spread.toml");
    return dir;
  }

  static void expectSingleProcessFile(const std::filesystem::path& file) {
    const ResultsContents contents = readResultsFile(file);
    testing::expectSameStudy(*reference_, contents);
    testing::expectBitIdenticalSeries(*reference_, contents);
    EXPECT_FALSE(contents.info.finished_utc.empty());
  }

  static std::filesystem::path* dir_;
  static ResultsContents* reference_;
};

std::filesystem::path* DistributedCliTest::dir_ = nullptr;
ResultsContents* DistributedCliTest::reference_ = nullptr;

TEST_F(DistributedCliTest, VersionSaysWhetherMpiIsBuiltIn) {
  const Outcome version = runTkasim({"--version"}, *dir_, "version");
  EXPECT_EQ(version.exit_code, 0);
#if TKASIM_MPI
  EXPECT_NE(version.out.find("with MPI (Open MPI"), std::string::npos) << version.out;
#else
  EXPECT_NE(version.out.find("without MPI"), std::string::npos) << version.out;
#endif
}

TEST_F(DistributedCliTest, ThreeShardsMergeToTheSingleProcessFile) {
  const auto dir = makeDir("shards");
  for (int i = 1; i <= 3; ++i) {
    const std::string index = std::to_string(i);
    const Outcome shard = runTkasim({"study", "spread.toml", "--shard", index + "/3", "-o",
                                     "part_" + index + ".h5", "--threads", "2"},
                                    dir, "shard_" + index);
    ASSERT_EQ(shard.exit_code, 0) << shard.err;
    EXPECT_NE(shard.out.find("4 cases: 4 completed"), std::string::npos) << shard.out;
    EXPECT_NE(shard.err.find("12 cases (shard " + index + "/3)"), std::string::npos) << shard.err;
  }
  const Outcome merge =
      runTkasim({"merge", "part_1.h5", "part_2.h5", "part_3.h5", "-o", "study.h5"}, dir, "merge");
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_NE(merge.out.find("merged 3 of 3 shards: 12 cases, 12 with results (12 completed)"),
            std::string::npos)
      << merge.out;
  expectSingleProcessFile(dir / "study.h5");

  // An existing output is not replaced without --overwrite.
  const Outcome again =
      runTkasim({"merge", "part_1.h5", "part_2.h5", "part_3.h5", "-o", "study.h5"}, dir, "again");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("study.h5 exists: pass --overwrite"), std::string::npos) << again.err;
}

TEST_F(DistributedCliTest, MergeOfMismatchedPartsIsRefused) {
  const auto dir = makeDir("mismatch");
  // Shard 1 of this study, shard 2 of the study with a longer activity.
  std::string longer = kStudy;
  longer.replace(longer.find("duration_s = 1.5"), 16, "duration_s = 1.6");
  std::ofstream(dir / "longer.toml") << longer;
  ASSERT_EQ(runTkasim({"study", "spread.toml", "--shard", "1/3", "-o", "part_1.h5"}, dir, "one")
                .exit_code,
            0);
  ASSERT_EQ(runTkasim({"study", "longer.toml", "--shard", "2/3", "-o", "part_2.h5"}, dir, "two")
                .exit_code,
            0);
  const Outcome merge = runTkasim(
      {"merge", "part_1.h5", "part_2.h5", "-o", "study.h5", "--allow-partial"}, dir, "merge");
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_NE(merge.err.find("part_2.h5: its input hash"), std::string::npos) << merge.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "study.h5"));

  const Outcome bad_shard =
      runTkasim({"study", "spread.toml", "--shard", "4/3", "-o", "x.h5"}, dir, "bad_shard");
  EXPECT_EQ(bad_shard.exit_code, 2);
  EXPECT_NE(bad_shard.err.find("--shard: shard '4/3' is out of range"), std::string::npos)
      << bad_shard.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.h5"));
}

#if TKASIM_MPI

// mpirun with the root permission of the environment above.
Outcome runMpi(int ranks, const std::vector<std::string>& args, const std::filesystem::path& dir,
               const std::string& log_name) {
  std::vector<std::string> command = {"mpirun", "-np", std::to_string(ranks), "--oversubscribe",
                                      TKASIM_EXECUTABLE};
  command.insert(command.end(), args.begin(), args.end());
  return runProcess(command, dir, log_name);
}

TEST_F(DistributedCliTest, TwoRanksWriteTheSingleProcessFile) {
  const auto dir = makeDir("mpi2");
  const Outcome run =
      runMpi(2, {"study", "spread.toml", "-o", "mpi.h5", "--threads", "1"}, dir, "mpi");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("12 cases, 2 MPI ranks x 1 threads"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("12 cases: 12 completed"), std::string::npos) << run.out;
  expectSingleProcessFile(dir / "mpi.h5");
}

TEST_F(DistributedCliTest, ThreeOversubscribedRanksWriteTheSingleProcessFile) {
  const auto dir = makeDir("mpi3");
  const Outcome run =
      runMpi(3, {"study", "spread.toml", "-o", "mpi.h5", "--threads", "1"}, dir, "mpi");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("3 MPI ranks x 1 threads"), std::string::npos) << run.err;
  expectSingleProcessFile(dir / "mpi.h5");
}

// An MPI run completes a file that a single process left unfinished.
TEST_F(DistributedCliTest, MpiResumeCompletesASingleProcessFile) {
  const auto dir = makeDir("mpi_resume");
  std::filesystem::copy_file(*dir_ / "single.h5", dir / "mpi.h5");
  {
    ResultsFile file = ResultsFile::openForUpdate(dir / "mpi.h5");
    for (const char* id : {"c0001", "c0005", "c0006", "c0010", "c0011"}) file.removeCase(id);
  }
  const Outcome run =
      runMpi(2, {"study", "spread.toml", "-o", "mpi.h5", "--resume", "--threads", "1"}, dir, "mpi");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("7 kept from the existing file; ran 5"), std::string::npos) << run.out;
  expectSingleProcessFile(dir / "mpi.h5");
}

// The processes whose parent is `parent`.
std::vector<pid_t> listChildren(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    if (fields >> state >> ppid && ppid == parent) children.push_back(std::stoi(name));
  }
  return children;
}

TEST_F(DistributedCliTest, KilledMpiJobResumesWithoutMpiToTheSingleProcessFile) {
  const auto dir = makeDir("mpi_kill");
  const testing::Process job =
      testing::startProcess({"mpirun", "-np", "2", "--oversubscribe", TKASIM_EXECUTABLE, "study",
                             "spread.toml", "-o", "killed.h5", "--threads", "1"},
                            dir, "killed");
  // Kill every process of the job (mpirun and its ranks) once the file holds a finished case.
  const auto deadline =
      std::chrono::steady_clock::now() + testing::scaleTestTime(std::chrono::minutes(4));
  std::size_t complete_before_kill = 0;
  while (complete_before_kill == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!std::filesystem::exists(dir / "killed.h5")) continue;
    try {
      complete_before_kill = testing::countComplete(readResultsFile(dir / "killed.h5", false));
    } catch (const std::exception&) {
      // read while the writer was in the middle of a write: try again
    }
  }
  ASSERT_GT(complete_before_kill, 0u) << testing::readText(job.err);
  const std::vector<pid_t> ranks = listChildren(job.pid);
  EXPECT_GE(ranks.size(), 2u);
  ASSERT_EQ(kill(job.pid, SIGKILL), 0);
  for (const pid_t rank : ranks) kill(rank, SIGKILL);
  EXPECT_EQ(testing::waitFor(job), -SIGKILL);
  // The ranks are gone once their new parent has reaped them (at most 5 s).
  for (int wait = 0; wait < 500; ++wait) {
    bool alive = false;
    for (const pid_t rank : ranks) alive = alive || kill(rank, 0) == 0;
    if (!alive) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const ResultsContents interrupted = readResultsFile(dir / "killed.h5");
  EXPECT_TRUE(interrupted.info.finished_utc.empty());
  const std::size_t complete = testing::countComplete(interrupted);
  EXPECT_LT(complete, 12u) << "every case had finished: the kill came too late to test anything";

  const Outcome resumed = runTkasim(
      {"study", "spread.toml", "-o", "killed.h5", "--resume", "--threads", "2"}, dir, "resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(complete) + " kept from the existing file"),
            std::string::npos)
      << resumed.out;
  expectSingleProcessFile(dir / "killed.h5");
}

// A Morris design of 4 trajectories over 2 parameters (12 short, shallow bends) with two
// outputs, one with a threshold: its analysis draws bootstrap resamples, so equal tables mean
// the same outputs in the same design order and the same seeded resampling.
constexpr const char* kSampledStudy = R"(
name = "sampled"
[activity]
duration_s = 1.0
settle_s = 0.2
end_flexion_deg = 40
[sampling]
method = "morris"
n = 4
seed = 5
[[sampling.parameter]]
key = "design.insert.tilt_deg"
uniform = [0, 6]
[[sampling.parameter]]
key = "subject.body_mass_kg"
uniform = [60, 100]
[[output]]
name = "pf_peak_bw"
channel = "force_pf"
measure = "peak"
per_body_weight = true
[[output]]
name = "rotation_change_deg"
channel = "axial_rotation"
measure = "change"
from_flexion_deg = 5
to_flexion_deg = 35
)";

// Every /analysis/<output>/<method> table of a file, with its group's unit and description and
// the table's excluded cases (its analysed_utc, a time, left out), as text to compare.
std::map<std::string, std::string> readAnalysisTables(const std::filesystem::path& path) {
  std::map<std::string, std::string> tables;
  const h5::Handle file =
      h5::takeFile(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path.string());
  if (!h5::hasLink(file.get(), "analysis")) return tables;
  const h5::Handle root =
      h5::takeGroup(H5Gopen2(file.get(), "analysis", H5P_DEFAULT), "open /analysis");
  for (const std::string& output : h5::listLinks(root.get())) {
    const h5::Handle group =
        h5::takeGroup(H5Gopen2(root.get(), output.c_str(), H5P_DEFAULT), "open " + output);
    for (const std::string& method : h5::listLinks(group.get())) {
      std::ostringstream text;
      text << h5::readStringAttribute(group.get(), "unit") << " | "
           << h5::readStringAttribute(group.get(), "description") << "\n";
      const h5::Handle table =
          h5::takeDataset(H5Dopen2(group.get(), method.c_str(), H5P_DEFAULT), "open " + method);
      text << "excluded: " << h5::readStringAttribute(table.get(), "excluded_cases") << "\n";
      const std::vector<h5::TableColumn> columns = h5::readTableColumns(group.get(), method);
      for (const h5::TableRow& row : h5::readTableRows(group.get(), method, columns)) {
        for (std::size_t c = 0; c < row.size(); ++c) {
          text << columns[c].name << "=";
          std::visit(
              [&](const auto& value) {
                if constexpr (std::is_same_v<std::decay_t<decltype(value)>, double>) {
                  char bits[32];
                  std::snprintf(bits, sizeof bits, "%a", value);  // every bit
                  text << bits;
                } else {
                  text << value;
                }
              },
              row[c]);
          text << " ";
        }
        text << "\n";
      }
      tables[output + "/" + method] = text.str();
    }
  }
  return tables;
}

TEST_F(DistributedCliTest, SampledStudyOnTwoRanksWritesTheSingleProcessAnalysis) {
  const auto dir = makeDir("mpi_sampled");
  std::ofstream(dir / "sampled.toml") << kSampledStudy;
  const Outcome single = runTkasim({"study", "sampled.toml", "-o", "single.h5", "--threads", "2"},
                                   dir, "sampled_single");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const Outcome run =
      runMpi(2, {"study", "sampled.toml", "-o", "mpi.h5", "--threads", "1"}, dir, "sampled_mpi");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("12 cases, 2 MPI ranks x 1 threads"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("analysis written to mpi.h5:/analysis"), std::string::npos) << run.err;

  const std::map<std::string, std::string> expected = readAnalysisTables(dir / "single.h5");
  ASSERT_EQ(expected.size(), 2u);
  EXPECT_EQ(expected.count("pf_peak_bw/morris"), 1u);
  EXPECT_EQ(expected.count("rotation_change_deg/morris"), 1u);
  EXPECT_EQ(readAnalysisTables(dir / "mpi.h5"), expected);
  // The outputs in /cases and every series too.
  const ResultsContents a = readResultsFile(dir / "single.h5");
  const ResultsContents b = readResultsFile(dir / "mpi.h5");
  testing::expectSameStudy(a, b);
  testing::expectBitIdenticalSeries(a, b);
}

#endif  // TKASIM_MPI

}  // namespace
}  // namespace tkasim::study
