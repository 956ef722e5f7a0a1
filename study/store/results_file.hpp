// The HDF5 results file of a run, a study or an optimisation: the layout of results/README.md.
//
// ResultsFile is the writer. It is not thread-safe: one thread owns it (ResultsQueue runs that
// thread for studies). Every write of a case ends with H5Fflush, in this order: the case's group
// /runs/<id> completely, its `complete` attribute last, flush; then its /cases row, flush. A
// process killed at any moment therefore leaves a file that holds every case written before,
// and a group without `complete` is a half-written one that readers ignore.
//
// Beside the file, while it is open for writing, the writer keeps an append-only journal
// (<file>.journal, removed by close()): one line per case stored and flushed, with the address
// of its /runs/<id> group, and one per case removed. When a write fails half-way (a full disk,
// a file-size limit), HDF5 1.10 may leave links in the file that point past its end; the groups
// of the cases stored before are intact, and repairResultsFile (results_repair.hpp) copies them,
// found by their journalled addresses, into a new file for --resume.
//
// readResultsFile() is the reader (used by --resume and the tests).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/sim/output_channels.hpp"
#include "study/store/case_columns.hpp"
#include "study/store/case_record.hpp"
#include "study/store/hdf5_util.hpp"

namespace tkasim::study {

// The attributes of `/`.
struct FileInfo {
  std::string kind;  // "run", "study" or "optimization"
  std::string name;
  std::string engine_version;
  std::string git_commit;
  // 1: the build's working tree had uncommitted changes (study/build_info.hpp), 0: it was
  // clean, -1: unknown (no git, or a file written before the flag existed).
  int git_dirty = -1;
  std::string host;
  std::string started_utc;
  std::string resumed_utc;   // empty unless the file was completed by --resume
  std::string finished_utc;  // empty while running or when killed

  friend bool operator==(const FileInfo&, const FileInfo&) = default;
};

// The datasets and attributes of `/provenance`.
struct Provenance {
  std::string input_toml;       // text of the file the user gave (empty for the built-in default)
  std::string input_path;       // its path as given (empty for the built-in default)
  std::string base_model_toml;  // the resolved base model, canonical and complete
  std::string command_line;     // the tkasim command line that wrote the file

  friend bool operator==(const Provenance&, const Provenance&) = default;
};

// Fills the engine version, git commit, host and start time of the running tkasim.
FileInfo makeFileInfo(std::string kind, std::string name);
// Current UTC time as ISO 8601, e.g. "2024-05-01T12:34:56Z".
std::string formatUtcNow();

class ResultsFile {
 public:
  // Creates (truncates) the file and writes its attributes and provenance.
  static ResultsFile create(const std::filesystem::path& path, const FileInfo& info,
                            const Provenance& provenance);
  // Opens an existing results file for writing (--resume). Throws InputError when it is not a
  // tkasim results file of a supported format version.
  static ResultsFile openForUpdate(const std::filesystem::path& path);

  ResultsFile(ResultsFile&&) noexcept = default;
  ResultsFile& operator=(ResultsFile&&) noexcept = default;
  ~ResultsFile() = default;

  const std::filesystem::path& path() const { return path_; }
  // The open HDF5 file, for writers of further groups in it (an optimisation's /evaluations).
  hid_t handle() const { return file_.get(); }

  void writeInfo(const FileInfo& info);
  void writeProvenance(const Provenance& provenance);
  // Replaces /cases with these columns and rows (row i at position i), and /case_columns with
  // the role, unit and description of every column of /cases: the fixed ones, then column_info
  // (one per column; empty: each a varied model key, described by the model registry), then the
  // summary figures (case_figures.hpp); flushes.
  void writeCaseTable(const std::vector<ParamColumn>& columns, const std::vector<CaseRow>& rows,
                      const std::vector<CaseColumnInfo>& column_info = {});
  // Rewrites one row of /cases (extending the table when the position is past its end), flushes.
  // The row goes to position row.index unless `position` is given (an optimisation keeps a few
  // evaluations, whose index is the evaluation's, at positions 0, 1, ...).
  void writeCaseRow(const CaseRow& row, std::optional<std::size_t> position = std::nullopt);
  // Rewrites the consecutive rows rows[0].index, rows[0].index + 1, ... of /cases in one write
  // (a study's batch of cases, study_runner.hpp), flushes.
  void writeCaseRows(std::span<const CaseRow> rows);
  // Writes /runs/<id> (replacing an old group of that id), flushes, then writes its row, with
  // the summary figures of record.run when record.row.figures is empty.
  void writeCase(const CaseRecord& record, std::optional<std::size_t> position = std::nullopt);
  // Writes /runs/<id> only (replacing an old group of that id), flushes and journals it.
  void writeRunGroup(const CaseRecord& record);
  // Removes /runs/<id> if present (a stale or half-written case).
  void removeCase(const std::string& id);
  void flush();
  // Gives up the file after a failed write without closing it: HDF5 1.10 crashes when it
  // closes a file whose writes failed (H5F__close_cb), and a close would write more of it. The
  // file stays as its last successful flush left it; the journal stays beside it.
  void abandon();
  // Flushes, closes and removes the journal; the destructor closes too but keeps the journal
  // (the file was not finished).
  void close();

 private:
  ResultsFile(std::filesystem::path path, h5::Handle file);
  void journal(const std::string& line);          // appends and syncs one line
  void writeRows(std::span<const CaseRow> rows);  // writeCaseRows without the flush

  std::filesystem::path path_;
  h5::Handle file_;
  std::shared_ptr<std::FILE> journal_;
  std::vector<ParamColumn> columns_;                                // of the current /cases table
  std::map<std::string, tkasim::ChannelInfo> catalogued_channels_;  // the rows of /channels
};

// What a reader finds in /runs/<id>.
struct StoredCase {
  CaseRecord record;      // record.row.params and record.row.index come from /cases
  bool complete = false;  // false: a half-written group (the writer was killed)
};

struct ResultsContents {
  FileInfo info;
  int format_version = 0;
  Provenance provenance;
  std::vector<ParamColumn> columns;
  std::vector<CaseRow> rows;                // /cases in file order
  std::map<std::string, StoredCase> cases;  // /runs, by id
};

// The run of one stored case with only the named channels (those it has): status, body weight
// and series, for measuring a kept case again (--resume). Throws InputError for a case the
// file does not hold completely.
RunResult readStoredRun(hid_t file, const std::string& id,
                        const std::vector<std::string>& channels);

// Reads a results file; without series, RunResult channels are left empty (cheap, for --resume).
// Throws InputError when the file is not a tkasim results file.
ResultsContents readResultsFile(const std::filesystem::path& path, bool with_series = true);

// The pieces readResultsFile is made of, for readers that keep the file open and read one
// object on request (study/store/results_reader.hpp). They throw InputError or
// std::runtime_error (HDF5) for what they cannot read.
void requireResultsFormat(hid_t file, const std::filesystem::path& path);
FileInfo readInfo(hid_t file);
Provenance readProvenance(hid_t file);
// The varied-parameter columns of the file's /cases, and its rows.
std::vector<ParamColumn> readColumns(hid_t file);
std::vector<CaseRow> readRows(hid_t file, const std::vector<ParamColumn>& columns);
// /runs/<id> (`runs` is the open /runs group, `id` one of its links); row.params, row.index
// are left empty.
StoredCase readCase(hid_t runs, const std::string& id, bool with_series);
// The same from the open group of case `id`.
StoredCase readCaseGroup(hid_t group, const std::string& id, bool with_series);
// <file>.journal: the writer's journal of `file` (see above).
std::filesystem::path journalPath(const std::filesystem::path& file);
// Largest series a reader accepts (samples; 512 MB of float64) and largest chunk of one.
constexpr std::uint64_t kMaxSeriesSamples = std::uint64_t{1} << 26;
constexpr std::uint64_t kMaxSeriesChunkSamples = std::uint64_t{1} << 20;
// The series `name`, one of the links of the open series group, after checking its shape, type,
// chunking and that its stored bytes can hold the samples it declares (InputError otherwise).
Channel readSeries(hid_t series_group, const std::string& name);
// Throws InputError (naming the group) unless every channel has the same number of samples.
void requireEqualSeriesLengths(const std::vector<Channel>& channels, hid_t series_group);

}  // namespace tkasim::study
