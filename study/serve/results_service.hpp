// What `tkasim serve` answers about one results file, as JSON (or CSV) bodies, independent of
// HTTP (study/serve/http_server.hpp routes requests here).
//
// The file is read lazily through the store's reader (study/store/results_reader.hpp): opening
// reads its attributes, provenance, /cases and the list of /runs, nothing of any series; a
// case's series are read when asked. A file a running study is still writing is read as well:
// before every answer the file's identity, size and modification time are compared with what
// was read, and when they changed the file is opened again (a read that fails while the writer
// is between flushes keeps the previous table, marked stale, and is retried on the next call).
// The summary figures of the finished cases (study/store/case_figures.hpp) are those /cases
// holds; for a file written before /cases held them they are computed by a background thread,
// reading a few channels per case, and the table shows them as they come.
//
// Thread-safe: every read of the file is serialised by one mutex; building a 3-D scene and
// writing JSON run outside it. Requests name cases and channels, which are looked up in the
// file's tables and links: a name that is not there is a NotFound, never a path.
//
// A file from anyone (issue 19): every read of the file (the opening, each reopening, each
// request's read and each case of the figures worker) runs first in a forked child process, as
// export-vtk's and --resume's first read does (study/store/results_guard.hpp), and then here,
// on the same HDF5 state: a read that kills the child (HDF5 1.10 decoding a damaged structure
// it has no checksum for) is an InputError naming the file, which the constructor throws and a
// request answers with status 500, instead of a crash of the server. Forking is safe because
// the mutex is held: no other thread of the server is inside HDF5 then.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "study/serve/case_scene.hpp"
#include "study/store/results_reader.hpp"

namespace tkasim::study {

// A request the service refuses: status 400 (malformed) or 404 (no such case or channel).
class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

class ResultsService {
 public:
  // Opens the file (throws InputError when it is not a readable tkasim results file) and
  // starts computing the summary figures.
  explicit ResultsService(std::filesystem::path file);
  ~ResultsService();
  ResultsService(const ResultsService&) = delete;
  ResultsService& operator=(const ResultsService&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // The file's name, kind and case count at opening, for the command's first line.
  std::string describe();

  // GET /api/file: {"file", "info": {file attributes}, "provenance": {...}, "optimization":
  // {attributes} or null, "figures": [{"name", "unit", "description"}], "channels": [{"name",
  // "unit", "description"}] (of the first complete run; [] before one)}.
  std::string getFile();
  // GET /api/cases: {"running" (finished_utc empty), "stale", "columns": [{"key", "type":
  // "number" | "text"}], "figures_pending": n, "cases": [{"index", "id", "label", "status",
  // "message", "wall_time_s", "params": [...], "run": bool, "figures": [...] or null}]}.
  std::string getCases();
  // GET /api/cases/<id>/channels: [{"name", "unit", "description"}] of that case's run.
  std::string getChannels(const std::string& id);
  // GET /api/cases/<id>/series?channel=..: {"id", "label", "samples", "channels": [{"name",
  // "unit", "description", "values"}]}, the channels in the order asked.
  std::string getSeries(const std::string& id, const std::vector<std::string>& channels);
  // GET /api/cases/<id>/scene: case_scene.hpp.
  std::string getScene(const std::string& id, const SceneOptions& options);
  // GET /api/cases/<id>/model: the row, the run's attributes, model_toml and overrides_toml.
  std::string getModel(const std::string& id);
  // GET /api/cases/<id>/csv: every channel of the run, one row per sample, header
  // `name [unit]`; NaN as an empty field.
  std::string getCsv(const std::string& id);
  // A file name for the CSV of a case: <study name>_<id>.csv, letters, digits, '_', '-', '.'.
  std::string makeCsvName(const std::string& id);
  // GET /api/evaluations: {"columns": [{"name", "type"}], "rows": [[...], ...]} of an
  // optimisation's /evaluations; RequestError 404 in a study.
  std::string getEvaluations();

  // Blocks until the figures of every finished case seen so far are computed (tests).
  void waitForFigures();
  // How many times the file was opened (1 + the reopenings after it changed).
  int countOpenings();

 private:
  struct FileStamp {
    std::uintmax_t device = 0, inode = 0, size = 0;
    std::int64_t mtime_ns = 0;
    friend bool operator==(const FileStamp&, const FileStamp&) = default;
  };
  struct Figures {
    std::string hash;
    std::vector<double> values;
  };

  static std::optional<FileStamp> stampFile(const std::filesystem::path& path);
  // Under mutex_: read() in a forked child first, then here; returns what it returns here.
  template <typename Read>
  auto readGuardedLocked(const Read& read);
  // Under mutex_: reopens and rereads the table when the file changed.
  void refreshLocked();
  void readStateLocked();
  // Under mutex_: the row of a case, or RequestError 404.
  const CaseRow& findRowLocked(const std::string& id) const;
  // Under mutex_: the case's complete record (with or without its series), or RequestError 404.
  StoredCase readCompleteCaseLocked(const std::string& id, bool with_series);
  std::vector<const CaseRow*> listFiguresToDoLocked() const;
  void runFiguresWorker();

  std::filesystem::path path_;
  std::mutex mutex_;  // guards everything below
  ResultsReader reader_;
  std::optional<FileStamp> stamp_;
  int openings_ = 1;
  bool stale_ = false;
  FileInfo info_;
  Provenance provenance_;
  std::optional<OptimizationAttributes> optimization_;
  CaseTable table_;
  std::vector<std::string> runs_;
  std::vector<ChannelInfo> channels_;  // of the first complete run
  std::map<std::string, Figures> figures_;
  std::list<std::pair<std::string, std::string>> scenes_;  // (key, JSON), most recent first

  std::condition_variable figures_changed_;
  bool stopping_ = false;
  std::thread figures_worker_;
};

}  // namespace tkasim::study
