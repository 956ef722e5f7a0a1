#include "study/runner/study_runner.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>

#include "engine/common/input_error.hpp"
#include "engine/common/toml_reader.hpp"
#include "study/runner/interrupt.hpp"
#include "study/sampling/sampling_store.hpp"
#include "study/store/case_figures.hpp"
#include "study/store/hdf5_util.hpp"
#include "study/store/results_repair.hpp"

namespace tkasim::study {
namespace {

// A case's row of /cases from what is known of it (resolved or not:
// study/sweep/resolved_study.hpp).
CaseRow makeRow(const ResolvedCase& c) {
  CaseRow row;
  row.index = c.spec.index;
  row.id = c.spec.id;
  row.label = c.spec.label;
  row.hash = c.hash;
  row.params = c.params;
  return row;
}

CaseJob makeJob(const ResolvedCase& c) {
  CaseJob job;
  job.row = makeRow(c);
  job.model_toml = c.model_toml;
  job.overrides_toml = c.overrides_toml;
  job.rejection = c.rejection;
  return job;
}

std::vector<CaseJob> makeJobs(const ResolvedStudy& study) {
  std::vector<CaseJob> jobs;
  for (const ResolvedCase& c : study.cases) jobs.push_back(makeJob(c));
  return jobs;
}

// The position of case `id` in rows of the study's expansion (ids follow positions: "baseline"
// first, then c0000, c0001, ...; study/sweep/case_expansion.hpp), or none when no row has it.
std::optional<std::size_t> findCasePosition(const std::vector<CaseRow>& rows,
                                            const std::string& id) {
  const std::size_t offset = !rows.empty() && rows.front().id == "baseline" ? 1 : 0;
  std::size_t position = 0;
  if (id != "baseline") {
    std::size_t number = 0;
    const char* digits = id.data() + std::min<std::size_t>(1, id.size());
    const auto [end, error] = std::from_chars(digits, id.data() + id.size(), number);
    if (id.empty() || id[0] != 'c' || error != std::errc() || end != id.data() + id.size()) {
      return std::nullopt;
    }
    position = number + offset;
  }
  if (position < rows.size() && rows[position].id == id) return position;
  return std::nullopt;
}

Provenance makeProvenance(const ResolvedStudy& study, const StudyOptions& options) {
  Provenance provenance;
  const bool built_in = study.spec.text.empty() && study.spec.base_model.empty();
  provenance.input_path = built_in ? "" : study.spec.source;
  provenance.input_toml = study.spec.text;
  provenance.base_model_toml = study.base_model_toml;
  provenance.command_line = options.command_line;
  return provenance;
}

// The existing file for --resume; a file its writer left unreadable (a failed write) is first
// repaired from its journal (results_repair.hpp).
ResultsContents readForResume(const std::filesystem::path& output) {
  try {
    return readResultsFile(output, false);
  } catch (const std::exception& error) {
    if (!hasJournal(output)) throw;
    const RepairReport repair = repairResultsFile(output);
    std::fprintf(stderr,
                 "tkasim: %s could not be read (%s)\ntkasim: repaired it from its journal: %zu "
                 "cases recovered, %zu lost; the damaged file is kept as %s\n",
                 output.c_str(), error.what(), repair.recovered, repair.lost.size(),
                 repair.damaged_copy.c_str());
    return readResultsFile(output, false);
  }
}

// What a sampled study adds next to /cases: /sampling, with the sampled cases' places in the
// design.
void writeStudyTables(const ResolvedStudy& study, const std::vector<SampledCaseRow>& sampled,
                      hid_t file) {
  if (study.design) {
    writeSampling(file, *study.spec.sampling, *study.design, sampled);
  } else if (h5::hasLink(file, "sampling")) {
    h5::check(H5Ldelete(file, "sampling", H5P_DEFAULT), "delete /sampling");
  }
}

// Sets the outputs of a case's row from its run (NaN when it did not complete or an output
// cannot be measured; the row's message then says why).
void measureOutputs(const ResolvedStudy& study, const RunResult& run, CaseRow& row) {
  if (study.spec.outputs.empty()) return;
  std::string problems;
  const std::vector<double> values = calcCaseOutputs(study.spec.outputs, run, problems);
  for (std::size_t i = 0; i < values.size(); ++i) row.params[study.output_column + i] = values[i];
  if (!problems.empty() && row.status == CaseStatus::Completed) {
    row.message = "outputs not measured: " + problems;
  }
}

// The file's /cases row of a case kept by --resume, when it records that finished case (its
// hash and outcome); end() otherwise. A writer stopped between a case's /runs group and its row
// leaves the row pending (outputs and figures NaN): they are then measured on the stored series.
std::vector<CaseRow>::const_iterator findFinishedRow(const ResultsContents& existing,
                                                     const CaseRow& row) {
  const std::optional<std::size_t> position = findCasePosition(existing.rows, row.id);
  const auto old_row = position ? existing.rows.begin() + static_cast<std::ptrdiff_t>(*position)
                                : std::find_if(existing.rows.begin(), existing.rows.end(),
                                               [&](const CaseRow& r) { return r.id == row.id; });
  if (old_row == existing.rows.end()) return old_row;
  const bool records_it = old_row->hash == row.hash && old_row->status == row.status;
  return records_it ? old_row : existing.rows.end();
}

// The outputs of a case kept by --resume: from the file's row when the file had the same output
// (name, unit and description in /case_columns), else measured again on the stored series.
void keepOutputs(const ResolvedStudy& study, const ResultsContents& existing,
                 const std::vector<CaseColumnInfo>& old_columns, hid_t file, CaseRow& row) {
  const auto old_row = findFinishedRow(existing, row);
  std::vector<std::size_t> to_measure;
  for (std::size_t i = 0; i < study.spec.outputs.size(); ++i) {
    const std::size_t column = study.output_column + i;
    const CaseColumnInfo& info = study.column_info[column];
    const bool same = std::any_of(old_columns.begin(), old_columns.end(), [&](const auto& old) {
      return old.name == info.name && old.role == info.role && old.unit == info.unit &&
             old.description == info.description;
    });
    std::size_t old_column = existing.columns.size();
    for (std::size_t c = 0; c < existing.columns.size(); ++c) {
      if (existing.columns[c].key == info.name) old_column = c;
    }
    if (same && old_row != existing.rows.end() && old_column < old_row->params.size() &&
        std::holds_alternative<double>(old_row->params[old_column])) {
      row.params[column] = old_row->params[old_column];
    } else {
      to_measure.push_back(i);
    }
  }
  if (to_measure.empty() || row.status != CaseStatus::Completed) return;
  std::vector<std::string> channels{"time", "flexion", "flexion_desired"};
  for (const OutputSpec& output : study.spec.outputs) channels.push_back(output.quantity.channel);
  const RunResult run = readStoredRun(file, row.id, channels);
  std::string problems;
  const std::vector<double> values = calcCaseOutputs(study.spec.outputs, run, problems);
  for (const std::size_t i : to_measure) row.params[study.output_column + i] = values[i];
  if (!problems.empty()) row.message = "outputs not measured: " + problems;
}

// The summary figures of a case kept by --resume: the file's, or, from a file written before
// /cases held them, measured on its stored series.
void keepFigures(const ResultsContents& existing, hid_t file, CaseRow& row) {
  const auto old_row = findFinishedRow(existing, row);
  if (old_row != existing.rows.end() && !old_row->figures.empty()) {
    row.figures = old_row->figures;
    return;
  }
  row.figures = calcCaseFigures(readStoredRun(file, row.id, listCaseFigureChannels()),
                                row.status == CaseStatus::Completed);
}

bool keepStored(const StoredCase& stored, const CaseRow& row, bool rerun_failed) {
  if (!stored.complete || stored.record.row.hash != row.hash) return false;
  const CaseStatus status = stored.record.row.status;
  return status == CaseStatus::Completed || (!rerun_failed && isFinished(status));
}

// The shard attributes of a file being completed must be those of this run: a shard's file
// completed as another shard (or as the whole study) would be merged wrongly.
void requireSameShard(const ResultsFile& file, const std::optional<Shard>& shard) {
  const std::optional<Shard> stored = readShardMarker(file.handle(), file.path());
  if (stored == shard) return;
  const auto describe = [](const std::optional<Shard>& s) {
    return s ? "shard " + toString(*s) : std::string("the whole study");
  };
  throw InputError(
      "the file holds " + describe(stored) + ", this run is " + describe(shard) +
          ": resume it with the same --shard, or merge the shards first (tkasim merge)",
      file.path().string());
}

}  // namespace

StudyCases makeStudyCases(const ResolvedStudy& study, const CaseFunction& run_case) {
  StudyCases cases;
  cases.jobs = makeJobs(study);
  cases.run_job = [&study, &run_case](std::size_t index) {
    return run_case(*study.cases[index].config);
  };
  if (!study.spec.outputs.empty()) {
    cases.finish_row = [&study](std::size_t, const RunResult& run, CaseRow& row) {
      measureOutputs(study, run, row);
    };
  }
  return cases;
}

void requireReadableModelTexts(const ResultsContents& contents, const std::filesystem::path& file) {
  for (const auto& [id, stored] : contents.cases) {
    if (!stored.complete || stored.record.model_toml.empty()) continue;
    try {
      parseTomlText(stored.record.model_toml, id);
    } catch (const InputError& error) {
      throw InputError("case " + id + " holds a model text that is not TOML (" + error.what() +
                           "): it was written by a tkasim that did not escape strings in model "
                           "text, or damaged, and its hash cannot be compared with this one's; "
                           "start afresh with --overwrite or another output file",
                       file.string());
    }
  }
}

std::size_t resolveBatchSize(const StudyOptions& options) {
  if (options.batch_cases > 0) return options.batch_cases;
  return std::max<std::size_t>(kMinBatchCases,
                               kBatchCasesPerThread * resolveThreadCount(options.threads));
}

namespace {

// What runStudy keeps while it runs a study batch by batch.
class StudyRun {
 public:
  StudyRun(CaseSource& source, const CaseFunction& run_case, const StudyOptions& options)
      : source_(source),
        study_(source.study()),
        run_case_(run_case),
        options_(options),
        provenance_(makeProvenance(study_, options)) {}

  StudyReport run();

 private:
  bool inShard(std::size_t i) const { return !options_.shard || options_.shard->owns(i); }
  bool makeRows();
  void openFile();
  void runBatch(std::size_t first, std::vector<ResolvedCase> cases);
  void showStoredOutcomes();

  CaseSource& source_;
  const ResolvedStudy& study_;
  const CaseFunction& run_case_;
  const StudyOptions& options_;
  const Provenance provenance_;
  StudyReport report_;
  std::vector<CaseRow> rows_;  // every case's, in expansion order
  std::vector<SampledCaseRow> sampled_;
  std::optional<ResultsContents> existing_;  // the file being completed (resume)
  std::vector<CaseColumnInfo> old_columns_;  // its /case_columns
  std::optional<ResultsFile> file_;
  FileInfo info_;
  std::optional<ProgressReporter> progress_;
  std::size_t stored_ = 0;  // cases the writer has stored
  std::size_t to_run_ = 0;  // cases handed to the runner
  // cases to run: of the shard, but those the file being completed holds finished
  std::size_t expected_ = 0;
};

// Every case's row as the table first holds it, one case at a time (a study's cases are not
// resolved yet). False when Ctrl-C came first.
bool StudyRun::makeRows() {
  const std::size_t count = source_.size();
  rows_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (interruptRequested()) return false;
    const ResolvedCase c = source_.peek(i);
    rows_.push_back(makeRow(c));
    if (c.spec.grid >= 0) {
      sampled_.push_back({c.spec.index, c.spec.grid, c.spec.grid_label, c.spec.point});
    }
  }
  return true;
}

// Until its batch is resolved, a case the file holds complete keeps the row of its stored
// outcome (hash, status, figures), so that a run stopped before it leaves the file as it was.
void StudyRun::showStoredOutcomes() {
  for (const auto& [id, stored] : existing_->cases) {
    const std::optional<std::size_t> position = findCasePosition(rows_, id);
    if (!position || !stored.complete) continue;
    CaseRow& row = rows_[*position];
    const CaseRow& old = stored.record.row;
    row.hash = old.hash;
    row.status = old.status;
    row.message = old.message;
    row.wall_time_s = old.wall_time_s;
    const auto old_row = findFinishedRow(*existing_, row);
    if (old_row != existing_->rows.end()) row.figures = old_row->figures;
  }
}

// Creates the results file, or opens the file being completed and removes the groups of cases
// the study does not have and the half-written ones; writes the table.
void StudyRun::openFile() {
  report_.wrote_file = true;
  if (existing_) {
    file_.emplace(ResultsFile::openForUpdate(options_.output));
    requireSameShard(*file_, options_.shard);
    old_columns_ = readCaseColumns(file_->handle());
    info_ = existing_->info;
    const FileInfo now = makeFileInfo(options_.kind, study_.spec.name);
    info_.kind = now.kind;
    info_.name = now.name;
    info_.engine_version = now.engine_version;
    info_.git_commit = now.git_commit;
    info_.git_dirty = now.git_dirty;
    info_.host = now.host;
    info_.resumed_utc = now.started_utc;
    info_.finished_utc.clear();
    file_->writeInfo(info_);
    file_->writeProvenance(provenance_);
    // The table first: a case about to be removed reads `pending` before its group goes.
    file_->writeCaseTable(study_.columns, rows_, study_.column_info);
    writeStudyTables(study_, sampled_, file_->handle());
    for (const auto& [id, stored] : existing_->cases) {
      if (!stored.complete || !findCasePosition(rows_, id)) file_->removeCase(id);
    }
  } else {
    info_ = makeFileInfo(options_.kind, study_.spec.name);
    file_.emplace(ResultsFile::create(options_.output, info_, provenance_));
    writeShardMarker(file_->handle(), options_.shard);
    file_->writeCaseTable(study_.columns, rows_, study_.column_info);
    writeStudyTables(study_, sampled_, file_->handle());
    file_->flush();
  }
}

// Decides which cases of the batch run (resume: a case whose stored group has its hash and a
// kept outcome is kept), writes the batch's rows, removes the groups it replaces, runs the rest
// through the single writer and takes their outcomes.
void StudyRun::runBatch(std::size_t first, std::vector<ResolvedCase> cases) {
  std::vector<CaseJob> jobs;
  std::vector<std::size_t> to_run;
  std::vector<std::string> replaced;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    CaseRow& row = rows_[first + k];
    row = makeRow(cases[k]);
    const StoredCase* stored = nullptr;
    if (existing_) {
      const auto found = existing_->cases.find(row.id);
      if (found != existing_->cases.end()) stored = &found->second;
    }
    if (stored && keepStored(*stored, row, options_.rerun_failed)) {
      const CaseRow& old = stored->record.row;
      row.status = old.status;
      row.message = old.message;
      row.wall_time_s = old.wall_time_s;
      keepOutputs(study_, *existing_, old_columns_, file_->handle(), row);
      keepFigures(*existing_, file_->handle(), row);
      report_.kept_count += inShard(first + k) ? 1 : 0;
    } else {
      if (stored) replaced.push_back(row.id);
      if (inShard(first + k)) to_run.push_back(k);
    }
    jobs.push_back(makeJob(cases[k]));
    cases[k].model_toml.clear();  // the job holds it
  }
  file_->writeCaseRows(std::span<const CaseRow>(rows_).subspan(first, cases.size()));
  for (const std::string& id : replaced) file_->removeCase(id);

  ResultsQueue queue(std::move(*file_));
  file_.reset();
  const JobFunction run_job = [&](std::size_t k) { return run_case_(*cases[k].config); };
  RowFinisher finish_row;
  if (!study_.spec.outputs.empty()) {
    finish_row = [this](std::size_t, const RunResult& run, CaseRow& row) {
      measureOutputs(study_, run, row);
    };
  }
  const RunnerOptions runner_options{options_.threads, options_.progress, finish_row,
                                     progress_ ? &*progress_ : nullptr};
  RunSummary summary = options_.executor
                           ? options_.executor(jobs, to_run, run_job, queue, runner_options)
                           : runCases(jobs, to_run, run_job, queue, runner_options);
  to_run_ += to_run.size();
  try {
    file_.emplace(queue.finish());
    stored_ += queue.storedCount();
  } catch (const std::exception& error) {
    throw std::runtime_error(
        "writing " + options_.output.string() + " failed after " +
        std::to_string(stored_ + queue.storedCount()) + " of the " +
        std::to_string(std::max(expected_, to_run_)) +
        " cases to run were stored (they are kept: free space, then run the same command with "
        "--resume): " +
        error.what());
  }
  for (std::size_t slot = 0; slot < to_run.size(); ++slot) {
    CaseOutcome& outcome = summary.outcomes[slot];
    CaseRow& row = rows_[first + to_run[slot]];
    row.status = outcome.status;
    row.message = outcome.message;
    row.wall_time_s = outcome.wall_time_s;
    report_.summary.outcomes.push_back(std::move(outcome));
  }
}

StudyReport StudyRun::run() {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t count = source_.size();
  for (std::size_t i = 0; i < count; ++i) report_.case_count += inShard(i) ? 1 : 0;
  if ((options_.resume || options_.rerun_failed) && std::filesystem::exists(options_.output)) {
    existing_.emplace(readForResume(options_.output));
    requireReadableModelTexts(*existing_, options_.output);
  }
  report_.interrupted = !makeRows();
  if (report_.interrupted) return report_;
  expected_ = report_.case_count;
  if (existing_) {
    showStoredOutcomes();
    for (std::size_t i = 0; i < count; ++i) {
      expected_ -= inShard(i) && isFinished(rows_[i].status) ? 1 : 0;
    }
  }
  if (!options_.executor) progress_.emplace(expected_, options_.progress);  // else its own
  const std::size_t batch = resolveBatchSize(options_);
  for (std::size_t first = 0; first < count; first += std::min(batch, count - first)) {
    std::vector<ResolvedCase> cases;
    const std::size_t end = first + std::min(batch, count - first);
    for (std::size_t i = first; i < end && !interruptRequested(); ++i) {
      cases.push_back(source_.resolve(i));
    }
    if (interruptRequested()) break;
    if (options_.check_cases) options_.check_cases(cases);
    if (!file_) openFile();
    runBatch(first, std::move(cases));
  }
  if (progress_) progress_->stop();
  report_.interrupted = interruptRequested();
  if (file_) {
    if (!report_.interrupted) info_.finished_utc = formatUtcNow();
    file_->writeInfo(info_);
    file_->close();
  }
  report_.summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const CaseRow& row = rows_[i];
    if (inShard(i) && row.status != CaseStatus::Completed) {
      report_.failures.push_back({row.id, row.label, row.status, row.message, row.wall_time_s});
    } else if (row.message.rfind("warning:", 0) == 0) {
      report_.warnings.push_back({row.id, row.label, row.status, row.message, row.wall_time_s});
    }
  }
  return report_;
}

}  // namespace

StudyReport runStudy(CaseSource& source, const CaseFunction& run_case,
                     const StudyOptions& options) {
  return StudyRun(source, run_case, options).run();
}

StudyReport runStudy(const ResolvedStudy& study, const CaseFunction& run_case,
                     const StudyOptions& options) {
  ResolvedCases source(study);
  return runStudy(source, run_case, options);
}

std::string formatReport(const StudyReport& report) {
  std::ostringstream out;
  out << report.case_count << (report.case_count == 1 ? " case: " : " cases: ")
      << report.case_count - report.failures.size() << " completed, " << report.failures.size()
      << " did not complete";
  if (report.kept_count > 0) out << "; " << report.kept_count << " kept from the existing file";
  out << "; ran " << report.summary.outcomes.size() << " in "
      << formatDuration(report.summary.wall_time_s) << "\n";
  if (!report.warnings.empty()) {
    out << "Completed cases with a warning:\n";
    for (const CaseOutcome& warned : report.warnings) {
      out << "  " << warned.id << " (" << warned.label << "): " << warned.message << "\n";
    }
  }
  if (!report.failures.empty()) {
    out << "Cases that did not complete:\n";
    for (const CaseOutcome& failure : report.failures) {
      out << "  " << failure.id << " (" << failure.label << "): " << toString(failure.status);
      if (!failure.message.empty()) out << ": " << failure.message;
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace tkasim::study
