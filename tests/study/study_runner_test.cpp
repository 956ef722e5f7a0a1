// Studies end to end with analytic case functions: a failing case among good ones, the same
// file whatever the thread count, and --resume / --rerun-failed completing an interrupted or
// edited study to exactly the file of an uninterrupted run.
#include "study/runner/study_runner.hpp"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "engine/common/input_error.hpp"
#include "study/runner/interrupt.hpp"
#include "study/store/case_columns.hpp"
#include "study/store/case_figures.hpp"
#include "study/store/hdf5_table.hpp"
#include "study_test_util.hpp"

namespace tkasim::study {
namespace {

constexpr const char* kStudy = R"(
name = "analytic"
[activity]
duration_s = 1.5
[baseline]
label = "reference"
[[axis]]
key = "design.insert.tilt_deg"
values = [0, 2, 5, 7]
[[axis]]
key = "design.insert.pivot_ml_mm"
values = [-5, 5]
)";

using testing::resolveText;
using testing::runAnalytic;
using testing::runAnalyticFailingAtTilt5;

StudyOptions makeOptions(const std::filesystem::path& output, int threads) {
  StudyOptions options;
  options.output = output;
  options.threads = threads;
  options.progress = ProgressMode::Silent;
  options.command_line = "study_runner_test";
  return options;
}

TEST(StudyRunnerTest, FailingCaseIsRecordedAndTheOthersRun) {
  const auto dir = testing::makeScratchDir("runner_failing");
  const ResolvedStudy study = resolveText(dir, kStudy);
  const StudyReport report =
      runStudy(study, runAnalyticFailingAtTilt5, makeOptions(dir / "s.h5", 2));
  EXPECT_EQ(report.case_count, 9u);
  EXPECT_FALSE(report.allCompleted());
  ASSERT_EQ(report.failures.size(), 2u);
  EXPECT_EQ(report.failures[0].id, "c0004");
  EXPECT_EQ(report.failures[0].status, CaseStatus::Failed);
  EXPECT_EQ(report.failures[0].message, "analytic failure at tilt 5");
  EXPECT_EQ(report.failures[1].id, "c0005");
  const std::string summary = formatReport(report);
  EXPECT_NE(summary.find("9 cases: 7 completed, 2 did not complete"), std::string::npos) << summary;
  EXPECT_NE(summary.find("c0005 (tilt_deg=5, pivot_ml_mm=5): failed: analytic failure at tilt 5"),
            std::string::npos)
      << summary;

  const ResultsContents contents = readResultsFile(dir / "s.h5");
  EXPECT_EQ(contents.info.kind, "study");
  EXPECT_EQ(contents.info.name, "analytic");
  EXPECT_FALSE(contents.info.finished_utc.empty());
  EXPECT_EQ(contents.provenance.input_toml, kStudy);
  EXPECT_EQ(contents.provenance.input_path, (dir / "study.toml").string());
  EXPECT_EQ(contents.provenance.base_model_toml, study.base_model_toml);
  EXPECT_EQ(contents.provenance.command_line, "study_runner_test");
  ASSERT_EQ(contents.rows.size(), 9u);
  EXPECT_EQ(contents.cases.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    const CaseRow& row = contents.rows[i];
    const ResolvedCase& c = study.cases[i];
    EXPECT_EQ(row.id, c.spec.id);
    EXPECT_EQ(row.label, c.spec.label);
    EXPECT_EQ(row.hash, c.hash);
    EXPECT_EQ(row.params, c.params);
    const StoredCase& stored = contents.cases.at(row.id);
    EXPECT_EQ(stored.record.model_toml, c.model_toml);
    if (c.config->design.insert.tilt_deg == 5) {
      EXPECT_EQ(row.status, CaseStatus::Failed);
      EXPECT_TRUE(stored.record.run.channels.empty());
    } else {
      EXPECT_EQ(row.status, CaseStatus::Completed);
      testing::expectSameChannels(stored.record.run, runAnalytic(*c.config), row.id);
    }
  }
}

TEST(StudyRunnerTest, SameFileWithOneAndTwoThreads) {
  const auto dir = testing::makeScratchDir("runner_threads");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runAnalyticFailingAtTilt5, makeOptions(dir / "one.h5", 1));
  runStudy(study, runAnalyticFailingAtTilt5, makeOptions(dir / "two.h5", 2));
  testing::expectSameStudy(readResultsFile(dir / "one.h5"), readResultsFile(dir / "two.h5"));
}

TEST(StudyRunnerTest, RerunFailedCompletesToTheUninterruptedFile) {
  const auto dir = testing::makeScratchDir("runner_rerun");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runAnalytic, makeOptions(dir / "reference.h5", 2));

  runStudy(study, runAnalyticFailingAtTilt5, makeOptions(dir / "resumed.h5", 2));
  StudyOptions resume = makeOptions(dir / "resumed.h5", 2);
  resume.resume = true;
  // --resume alone keeps the failures: they finished, with the same hash.
  const StudyReport kept = runStudy(study, runAnalytic, resume);
  EXPECT_EQ(kept.kept_count, 9u);
  EXPECT_EQ(kept.summary.outcomes.size(), 0u);
  EXPECT_EQ(kept.failures.size(), 2u);
  // --rerun-failed runs exactly those two again.
  resume.rerun_failed = true;
  const StudyReport rerun = runStudy(study, runAnalytic, resume);
  EXPECT_EQ(rerun.kept_count, 7u);
  ASSERT_EQ(rerun.summary.outcomes.size(), 2u);
  EXPECT_TRUE(rerun.allCompleted());
  const ResultsContents resumed = readResultsFile(dir / "resumed.h5");
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"), resumed);
  EXPECT_FALSE(resumed.info.resumed_utc.empty());
  EXPECT_FALSE(resumed.info.finished_utc.empty());
}

TEST(StudyRunnerTest, ResumeRerunsHalfWrittenAndPendingCases) {
  const auto dir = testing::makeScratchDir("runner_half_written");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runAnalytic, makeOptions(dir / "reference.h5", 2));
  runStudy(study, runAnalytic, makeOptions(dir / "killed.h5", 2));
  // Make the file look like one killed while writing c0002 and before c0006 had finished.
  {
    ResultsFile file = ResultsFile::openForUpdate(dir / "killed.h5");
    file.removeCase("c0006");
  }
  hid_t file = H5Fopen((dir / "killed.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Adelete_by_name(file, "/runs/c0002", "complete", H5P_DEFAULT), 0);
  H5Fclose(file);
  ASSERT_FALSE(readResultsFile(dir / "killed.h5").cases.at("c0002").complete);

  StudyOptions resume = makeOptions(dir / "killed.h5", 1);
  resume.resume = true;
  const StudyReport report = runStudy(study, runAnalytic, resume);
  EXPECT_EQ(report.kept_count, 7u);
  ASSERT_EQ(report.summary.outcomes.size(), 2u);
  EXPECT_EQ(report.summary.outcomes[0].id, "c0002");
  EXPECT_EQ(report.summary.outcomes[1].id, "c0006");
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"),
                           readResultsFile(dir / "killed.h5"));
}

TEST(StudyRunnerTest, ResumeAfterAnEditRerunsTheChangedCasesOnly) {
  const auto dir = testing::makeScratchDir("runner_edit");
  runStudy(resolveText(dir, kStudy), runAnalytic, makeOptions(dir / "edited.h5", 2));
  // Tilt 7 becomes 6 and the pivot axis loses its second value.
  std::string edited = kStudy;
  edited.replace(edited.find("[0, 2, 5, 7]"), 12, "[0, 2, 5, 6]");
  edited.replace(edited.find("[-5, 5]"), 7, "[-5]");
  const ResolvedStudy study = resolveText(dir, edited);
  ASSERT_EQ(study.cases.size(), 5u);
  StudyOptions resume = makeOptions(dir / "edited.h5", 2);
  resume.resume = true;
  const StudyReport report = runStudy(study, runAnalytic, resume);
  // Kept: baseline, c0000 (0, -5); c0001 and c0002 are now other models; c0003 is tilt 6.
  EXPECT_EQ(report.kept_count, 2u);
  EXPECT_EQ(report.summary.outcomes.size(), 3u);
  runStudy(study, runAnalytic, makeOptions(dir / "reference.h5", 2));
  const ResultsContents contents = readResultsFile(dir / "edited.h5");
  EXPECT_EQ(contents.cases.size(), 5u);  // the groups of c0004 ... c0007 are gone
  EXPECT_EQ(contents.provenance.input_toml, edited);
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"), contents);
}

// A file written before model text escaped its strings holds a model text that is not TOML; its
// hash was made of that text, so --resume refuses it instead of running every case again.
TEST(StudyRunnerTest, ResumeRefusesAFileWhoseModelTextIsNotToml) {
  const auto dir = testing::makeScratchDir("runner_unescaped");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runAnalytic, makeOptions(dir / "old.h5", 2));
  {
    ResultsContents contents = readResultsFile(dir / "old.h5");
    CaseRecord record = contents.cases.at("c0001").record;
    record.model_toml = "name = \"two\nlines\"\n";  // a raw newline in a basic string
    ResultsFile file = ResultsFile::openForUpdate(dir / "old.h5");
    file.writeCase(record);
  }
  StudyOptions resume = makeOptions(dir / "old.h5", 1);
  resume.resume = true;
  try {
    runStudy(study, runAnalytic, resume);
    ADD_FAILURE() << "resumed";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.file(), (dir / "old.h5").string());
    EXPECT_NE(what.find("case c0001 holds a model text that is not TOML"), std::string::npos)
        << what;
    EXPECT_NE(what.find("--overwrite"), std::string::npos) << what;
  }
  EXPECT_TRUE(readResultsFile(dir / "old.h5").cases.at("c0000").complete);  // nothing changed
}

// A bend of 90 (1 + tilt / 10) deg over 1 s after a 0.2 s settling hold, whose hold carries
// values no summary figure may take: flexion f, medial_ap -f/10 mm (-50 in the hold), force_pf
// 10 f N (1e5 N in the hold), axial_rotation f/20 deg (30 in the hold); body weight 800 N.
RunResult runBend(const ModelConfig& config) {
  RunResult run;
  run.body_weight_N = 800;
  const double peak_deg = 90 * (1 + config.design.insert.tilt_deg / 10);
  Channel time{"time", "s", "", {}}, flexion{"flexion", "deg", "", {}};
  Channel ap{"medial_ap", "mm", "", {}}, pf{"force_pf", "N", "", {}};
  Channel rotation{"axial_rotation", "deg", "", {}};
  for (int k = -20; k <= 100; ++k) {
    const double t = k / 100.0;
    const double f = t < 0 ? 0 : peak_deg * t;
    time.values.push_back(t);
    flexion.values.push_back(f);
    ap.values.push_back(t < 0 ? -50 : -f / 10);
    pf.values.push_back(t < 0 ? 1e5 : 10 * f);
    rotation.values.push_back(t < 0 ? 30 : f / 20);
  }
  run.channels = {time, flexion, ap, pf, rotation};
  run.end_time_s = 1;
  return run;
}

double readFigure(const CaseRow& row, const std::string& name) {
  const std::vector<CaseFigure>& figures = listCaseFigures();
  for (std::size_t k = 0; k < figures.size(); ++k)
    if (figures[k].name == name && k < row.figures.size()) return row.figures[k];
  ADD_FAILURE() << row.id << ": no figure " << name;
  return NAN;
}

TEST(StudyRunnerTest, SummaryFiguresAndUnitsOfEveryColumnAreStoredWithTheCases) {
  const auto dir = testing::makeScratchDir("runner_figures");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runBend, makeOptions(dir / "s.h5", 2));
  const ResultsContents contents = readResultsFile(dir / "s.h5");
  ASSERT_EQ(contents.rows.size(), 9u);
  for (const CaseRow& row : contents.rows) {
    const double tilt = std::get<double>(row.params[0]);
    const double peak_deg = 90 * (1 + tilt / 10);
    ASSERT_EQ(row.figures.size(), listCaseFigures().size()) << row.id;
    EXPECT_DOUBLE_EQ(readFigure(row, "flexion_max_deg"), peak_deg) << row.id;
    EXPECT_DOUBLE_EQ(readFigure(row, "medial_ap_min_mm"), -peak_deg / 10) << row.id;
    EXPECT_DOUBLE_EQ(readFigure(row, "medial_rollback_mm"), -peak_deg / 10) << row.id;
    EXPECT_DOUBLE_EQ(readFigure(row, "peak_pf_bw"), 10 * peak_deg / 800) << row.id;
    EXPECT_NEAR(readFigure(row, "int_rot_20deg_deg"), 1.0, 1e-12) << row.id;  // 20 / 20
    EXPECT_TRUE(std::isnan(readFigure(row, "peak_tf_total_bw"))) << row.id;   // no channel
  }
  // /case_columns: a row per /cases column, in its order, with the unit.
  hid_t file = H5Fopen((dir / "s.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const std::vector<CaseColumnInfo> info = readCaseColumns(file);
  const std::vector<h5::TableColumn> columns = h5::readTableColumns(file, "cases");
  H5Fclose(file);
  ASSERT_EQ(info.size(), columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) EXPECT_EQ(info[c].name, columns[c].name);
  const auto unit_of = [&](const std::string& name) {
    for (const CaseColumnInfo& c : info)
      if (c.name == name) return c.role + " " + c.unit;
    return std::string("none");
  };
  EXPECT_EQ(unit_of("wall_time_s"), "case s");
  EXPECT_EQ(unit_of("design.insert.tilt_deg"), "parameter deg");
  EXPECT_EQ(unit_of("design.insert.pivot_ml_mm"), "parameter mm");
  EXPECT_EQ(unit_of("peak_pf_bw"), "figure BW");
  EXPECT_EQ(unit_of("int_rot_20deg_deg"), "figure deg");
}

// --resume of `file` with a case function that fails the test if any case runs again.
StudyReport resumeRunningNothing(const ResolvedStudy& study, const std::filesystem::path& file) {
  StudyOptions resume = makeOptions(file, 1);
  resume.resume = true;
  return runStudy(
      study, [](const ModelConfig&) -> RunResult { throw std::runtime_error("ran again"); },
      resume);
}

// A file written before /cases held the figures (and /case_columns): --resume keeps its cases
// and measures their figures on the stored series, running nothing.
TEST(StudyRunnerTest, ResumeOfAFileWithoutFiguresMeasuresThemOnTheStoredSeries) {
  const auto dir = testing::makeScratchDir("runner_old_file");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runBend, makeOptions(dir / "reference.h5", 2));
  runStudy(study, runBend, makeOptions(dir / "old.h5", 2));
  {
    hid_t file = H5Fopen((dir / "old.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    std::vector<h5::TableColumn> old_columns;
    for (const h5::TableColumn& c : h5::readTableColumns(file, "cases")) {
      const bool figure = std::any_of(listCaseFigures().begin(), listCaseFigures().end(),
                                      [&](const CaseFigure& f) { return f.name == c.name; });
      if (!figure) old_columns.push_back(c);
    }
    const std::vector<h5::TableRow> rows = h5::readTableRows(file, "cases", old_columns);
    ASSERT_GE(H5Ldelete(file, "cases", H5P_DEFAULT), 0);
    ASSERT_GE(H5Ldelete(file, "case_columns", H5P_DEFAULT), 0);
    h5::createTable(file, "cases", old_columns, rows);
    H5Fclose(file);
  }
  for (const CaseRow& row : readResultsFile(dir / "old.h5", false).rows)
    EXPECT_TRUE(row.figures.empty()) << row.id;

  const StudyReport report = resumeRunningNothing(study, dir / "old.h5");
  EXPECT_EQ(report.kept_count, 9u);
  EXPECT_TRUE(report.allCompleted());
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"), readResultsFile(dir / "old.h5"));
}

// A writer stopped after a case's /runs group and before its /cases row leaves a complete group
// behind a pending row (figures NaN): --resume keeps the case and measures its figures on the
// stored series instead of copying the pending row's.
TEST(StudyRunnerTest, ResumeAfterAStopBetweenACaseAndItsRowMeasuresItsFigures) {
  const auto dir = testing::makeScratchDir("runner_row_not_written");
  const ResolvedStudy study = resolveText(dir, kStudy);
  runStudy(study, runBend, makeOptions(dir / "reference.h5", 2));
  runStudy(study, runBend, makeOptions(dir / "stopped.h5", 2));
  {
    CaseRow row = readResultsFile(dir / "stopped.h5", false).rows.at(3);
    row.status = CaseStatus::Pending;
    row.message.clear();
    row.wall_time_s = std::numeric_limits<double>::quiet_NaN();
    row.figures.clear();
    ResultsFile::openForUpdate(dir / "stopped.h5").writeCaseRow(row);
  }
  const ResultsContents stopped = readResultsFile(dir / "stopped.h5", false);
  ASSERT_TRUE(stopped.cases.at(stopped.rows[3].id).complete);
  ASSERT_TRUE(std::isnan(readFigure(stopped.rows[3], "flexion_max_deg")));

  const StudyReport report = resumeRunningNothing(study, dir / "stopped.h5");
  EXPECT_EQ(report.kept_count, 9u);
  EXPECT_TRUE(report.allCompleted());
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"),
                           readResultsFile(dir / "stopped.h5"));
}

// A StudyStream run in batches of 2 (the last one short) writes the file of the study resolved
// whole and run in one batch: the batch size changes nothing a file holds.
TEST(StudyRunnerTest, StreamedBatchesWriteTheFileOfOneBatch) {
  const auto dir = testing::makeScratchDir("runner_batches");
  const ResolvedStudy whole = resolveText(dir, kStudy);
  StudyOptions one_batch = makeOptions(dir / "whole.h5", 2);
  one_batch.batch_cases = SIZE_MAX;
  runStudy(whole, runAnalyticFailingAtTilt5, one_batch);
  StudyStream stream(readStudyFile(dir / "study.toml"));
  StudyOptions batches = makeOptions(dir / "batches.h5", 2);
  batches.batch_cases = 2;
  const StudyReport report = runStudy(stream, runAnalyticFailingAtTilt5, batches);
  EXPECT_EQ(report.case_count, 9u);
  EXPECT_EQ(report.summary.outcomes.size(), 9u);
  EXPECT_EQ(report.failures.size(), 2u);
  testing::expectSameStudy(readResultsFile(dir / "whole.h5"), readResultsFile(dir / "batches.h5"));
}

// A CaseSource that counts the models resolved, to bound what a streamed run holds.
class CountingSource final : public CaseSource {
 public:
  explicit CountingSource(CaseSource& source) : source_(source) {}
  const ResolvedStudy& study() const override { return source_.study(); }
  std::size_t size() const override { return source_.size(); }
  ResolvedCase peek(std::size_t index) const override { return source_.peek(index); }
  ResolvedCase resolve(std::size_t index) override {
    ++resolved;
    return source_.resolve(index);
  }
  std::atomic<std::size_t> resolved{0};

 private:
  CaseSource& source_;
};

// Ctrl-C (SIGINT to the process) while the third case runs: the running batch finishes, no
// other starts, the file lists every case (the cases of batches not reached with no hash yet),
// and --resume in other batches completes it to the uninterrupted file.
TEST(StudyRunnerTest, InterruptedStreamStopsAtItsBatchAndResumesToTheWholeFile) {
  const auto dir = testing::makeScratchDir("runner_interrupt");
  const ResolvedStudy whole = resolveText(dir, kStudy);
  runStudy(whole, runAnalytic, makeOptions(dir / "reference.h5", 1));
  installInterruptHandler();
  std::atomic<int> runs{0};
  const auto interrupting = [&](const ModelConfig& config) {
    if (++runs == 3) raise(SIGINT);
    return runAnalytic(config);
  };
  StudyStream stream(readStudyFile(dir / "study.toml"));
  CountingSource counting(stream);
  StudyOptions batches = makeOptions(dir / "interrupted.h5", 1);
  batches.batch_cases = 4;
  const StudyReport report = runStudy(counting, interrupting, batches);
  clearInterruptRequest();
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(runs.load(), 3);
  EXPECT_EQ(counting.resolved.load(), 4u) << "a batch of 4 was resolved, and no more";
  const ResultsContents interrupted = readResultsFile(dir / "interrupted.h5");
  EXPECT_TRUE(interrupted.info.finished_utc.empty());
  ASSERT_EQ(interrupted.rows.size(), 9u);
  std::size_t complete = 0;
  for (const auto& [id, stored] : interrupted.cases) complete += stored.complete ? 1 : 0;
  EXPECT_EQ(complete, 3u);
  EXPECT_FALSE(interrupted.rows[3].hash.empty()) << "resolved in the first batch";
  EXPECT_EQ(interrupted.rows[3].status, CaseStatus::Pending);
  EXPECT_TRUE(interrupted.rows[4].hash.empty()) << "in a batch not reached";
  EXPECT_EQ(interrupted.rows[8].id, "c0007");

  StudyOptions resume = makeOptions(dir / "interrupted.h5", 2);
  resume.resume = true;
  resume.batch_cases = 3;
  StudyStream again(readStudyFile(dir / "study.toml"));
  const StudyReport resumed = runStudy(again, runAnalytic, resume);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.kept_count, 3u);
  EXPECT_EQ(resumed.summary.outcomes.size(), 6u);
  testing::expectSameStudy(readResultsFile(dir / "reference.h5"),
                           readResultsFile(dir / "interrupted.h5"));
}

// A study of 10^6 cases (1000 x 1000): every row is written at once, unresolved, and the run
// holds one batch of resolved models at a time. Ctrl-C as the fifth case runs stops it after
// its batch.
TEST(StudyRunnerTest, MillionCaseStudyResolvesOneBatchAtATime) {
  const auto dir = testing::makeScratchDir("runner_million");
  std::string text = "name = \"million\"\n[[axis]]\nkey = \"design.insert.tilt_deg\"\n";
  text += "range = { start = 0, stop = 9.99, step = 0.01 }\n";
  text += "[[axis]]\nkey = \"design.insert.pivot_ml_mm\"\n";
  text += "range = { start = -4.995, stop = 4.995, step = 0.01 }\n";
  std::ofstream(dir / "million.toml") << text;
  StudyStream stream(readStudyFile(dir / "million.toml"));
  ASSERT_EQ(stream.size(), 1000000u);
  CountingSource counting(stream);
  installInterruptHandler();
  std::atomic<int> runs{0};
  const auto interrupting = [&](const ModelConfig& config) {
    if (++runs == 5) raise(SIGINT);
    return runAnalytic(config);
  };
  StudyOptions options = makeOptions(dir / "million.h5", 2);
  const StudyReport report = runStudy(counting, interrupting, options);
  clearInterruptRequest();
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(report.case_count, 1000000u);
  const std::size_t batch = resolveBatchSize(options);
  EXPECT_EQ(counting.resolved.load(), batch) << "only the first batch was resolved";
  EXPECT_EQ(report.summary.outcomes.size(), batch);
  EXPECT_GE(runs.load(), 5);
  EXPECT_LE(runs.load(), 6) << "a case started after Ctrl-C (one may have been starting)";
  hid_t file = H5Fopen((dir / "million.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(h5::countTableRows(file, "cases"), 1000000u);
  H5Fclose(file);
}

}  // namespace
}  // namespace tkasim::study
