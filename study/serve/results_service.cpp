#include "study/serve/results_service.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "engine/common/input_error.hpp"
#include "study/serve/json_writer.hpp"
#include "study/store/case_figures.hpp"
#include "study/store/results_guard.hpp"

namespace tkasim::study {
namespace {

constexpr std::size_t kSceneCacheSize = 4;
constexpr std::size_t kMaxChannelsPerRequest = 256;
constexpr int kChannelListAttempts = 5;  // runs tried per refresh for the channel list

void writeChannelInfos(JsonWriter& json, const std::vector<ChannelInfo>& channels) {
  json.beginArray();
  for (const ChannelInfo& c : channels)
    json.beginObject()
        .key("name")
        .value(c.name)
        .key("unit")
        .value(c.unit)
        .key("description")
        .value(c.description)
        .endObject();
  json.endArray();
}

void writeInfo(JsonWriter& json, const FileInfo& info) {
  json.beginObject();
  json.key("kind").value(info.kind).key("name").value(info.name);
  json.key("engine_version").value(info.engine_version).key("git_commit").value(info.git_commit);
  json.key("git_dirty").value(static_cast<std::int64_t>(info.git_dirty));
  json.key("host").value(info.host).key("started_utc").value(info.started_utc);
  json.key("resumed_utc").value(info.resumed_utc).key("finished_utc").value(info.finished_utc);
  json.endObject();
}

void writeRowFields(JsonWriter& json, const CaseRow& row) {
  json.key("index").value(row.index).key("id").value(row.id).key("label").value(row.label);
  json.key("hash").value(row.hash).key("status").value(toString(row.status));
  json.key("message").value(row.message).key("wall_time_s").value(row.wall_time_s);
  json.key("params").beginArray();
  for (const ParamValue& p : row.params) {
    if (const double* number = std::get_if<double>(&p)) {
      json.value(*number);
    } else {
      json.value(std::get<std::string>(p));
    }
  }
  json.endArray();
}

void appendCsvNumber(std::string& out, double v) {
  if (!std::isfinite(v)) return;  // an empty field
  char buffer[32];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

void appendCsvText(std::string& out, const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos;
  if (!quote) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

// The reader of a file that a child process opened first (results_guard.hpp).
ResultsReader openInChildFirst(const std::filesystem::path& path) {
  readInChildFirst(path, [&] { const ResultsReader probe(path); });
  return ResultsReader(path);
}

}  // namespace

template <typename Read>
auto ResultsService::readGuardedLocked(const Read& read) {
  readInChildFirst(path_, [&] { read(); });
  return read();
}

ResultsService::ResultsService(std::filesystem::path file)
    : path_(std::move(file)), reader_(openInChildFirst(path_)), stamp_(stampFile(path_)) {
  readGuardedLocked([this] { readStateLocked(); });  // no other thread yet
  figures_worker_ = std::thread([this] { runFiguresWorker(); });
}

ResultsService::~ResultsService() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  figures_changed_.notify_all();
  figures_worker_.join();
}

std::optional<ResultsService::FileStamp> ResultsService::stampFile(
    const std::filesystem::path& path) {
  struct stat s {};
  if (::stat(path.c_str(), &s) != 0) return std::nullopt;
  return FileStamp{static_cast<std::uintmax_t>(s.st_dev), static_cast<std::uintmax_t>(s.st_ino),
                   static_cast<std::uintmax_t>(s.st_size),
                   std::int64_t{s.st_mtim.tv_sec} * 1'000'000'000 + s.st_mtim.tv_nsec};
}

void ResultsService::readStateLocked() {
  FileInfo info = reader_.readInfo();
  Provenance provenance = reader_.readProvenance();
  std::optional<OptimizationAttributes> optimization = reader_.readOptimizationAttributes();
  CaseTable table = reader_.readCaseTable();
  const std::vector<std::string> run_list = reader_.listRuns();
  std::vector<std::string> runs(run_list.begin(), run_list.end());
  std::sort(runs.begin(), runs.end());
  std::vector<ChannelInfo> channels = channels_;
  if (channels.empty()) {
    int attempts = 0;
    for (const CaseRow& row : table.rows) {
      if (!isFinished(row.status) || !std::binary_search(runs.begin(), runs.end(), row.id))
        continue;
      if (const auto listed = reader_.listChannels(row.id); listed && !listed->empty()) {
        channels = *listed;
        break;
      }
      if (++attempts == kChannelListAttempts) break;
    }
  }
  info_ = std::move(info);
  provenance_ = std::move(provenance);
  optimization_ = std::move(optimization);
  table_ = std::move(table);
  runs_ = std::move(runs);
  channels_ = std::move(channels);
}

void ResultsService::refreshLocked() {
  const std::optional<FileStamp> now = stampFile(path_);
  if (!now || now == stamp_) return;  // unchanged (or gone: keep what was read)
  try {
    readGuardedLocked([this] { reader_.reopen(); });
    ++openings_;
    if (!stamp_ || stamp_->device != now->device || stamp_->inode != now->inode) {
      // Another file under the same name (--overwrite): nothing read before holds.
      channels_.clear();
      figures_.clear();
      scenes_.clear();
    }
    readGuardedLocked([this] { readStateLocked(); });
    stamp_ = now;
    stale_ = false;
    // Figures that failed to read (the writer was between flushes) are tried again.
    for (auto it = figures_.begin(); it != figures_.end();)
      it = it->second.values.empty() ? figures_.erase(it) : std::next(it);
  } catch (const std::exception&) {
    stale_ = true;  // keep the previous state; the next call tries again
  }
  figures_changed_.notify_all();
}

std::string ResultsService::describe() {
  const std::lock_guard lock(mutex_);
  std::size_t finished = 0;
  for (const CaseRow& row : table_.rows) finished += isFinished(row.status) ? 1 : 0;
  return info_.kind + " '" + info_.name + "', " + std::to_string(table_.rows.size()) + " cases (" +
         std::to_string(finished) + " finished)";
}

const CaseRow& ResultsService::findRowLocked(const std::string& id) const {
  for (const CaseRow& row : table_.rows)
    if (row.id == id) return row;
  throw RequestError(404, "no case '" + id + "' in " + path_.filename().string());
}

StoredCase ResultsService::readCompleteCaseLocked(const std::string& id, bool with_series) {
  const CaseRow& row = findRowLocked(id);
  if (!std::binary_search(runs_.begin(), runs_.end(), id))
    throw RequestError(
        404, "case '" + id + "' has no run yet (status " + std::string(toString(row.status)) + ")");
  std::optional<StoredCase> stored =
      readGuardedLocked([&] { return reader_.readCase(id, with_series); });
  if (!stored || !stored->complete)
    throw RequestError(404, "case '" + id + "' has no complete run (it is being written)");
  stored->record.row.index = row.index;
  stored->record.row.params = row.params;
  return std::move(*stored);
}

std::string ResultsService::getFile() {
  const std::lock_guard lock(mutex_);
  refreshLocked();
  JsonWriter json;
  json.beginObject();
  json.key("file").value(path_.filename().string());
  json.key("info");
  writeInfo(json, info_);
  json.key("provenance").beginObject();
  json.key("input_path").value(provenance_.input_path);
  json.key("command_line").value(provenance_.command_line);
  json.key("input_toml").value(provenance_.input_toml);
  json.key("base_model_toml").value(provenance_.base_model_toml);
  json.endObject();
  json.key("optimization");
  if (optimization_) {
    const OptimizationAttributes& a = *optimization_;
    json.beginObject();
    json.key("algorithm").value(a.algorithm).key("objective").value(a.objective);
    json.key("starts").value(a.starts).key("seed").value(a.seed);
    json.key("max_evaluations").value(a.max_evaluations).key("stop_reason").value(a.stop_reason);
    json.key("best_index").value(a.best_index).key("best_id").value(a.best_id);
    json.key("initial_id").value(a.initial_id);
    json.endObject();
  } else {
    json.null();
  }
  json.key("figures").beginArray();
  for (const CaseFigure& f : listCaseFigures())
    json.beginObject()
        .key("name")
        .value(f.name)
        .key("unit")
        .value(f.unit)
        .key("description")
        .value(f.description)
        .endObject();
  json.endArray();
  json.key("channels");
  writeChannelInfos(json, channels_);
  json.endObject();
  return json.take();
}

std::string ResultsService::getCases() {
  const std::lock_guard lock(mutex_);
  refreshLocked();
  JsonWriter json;
  json.beginObject();
  json.key("running").value(info_.finished_utc.empty());
  json.key("stale").value(stale_);
  json.key("columns").beginArray();
  for (const ParamColumn& c : table_.columns)
    json.beginObject()
        .key("key")
        .value(c.key)
        .key("type")
        .value(c.type == ParamColumn::Type::Number ? "number" : "text")
        .endObject();
  json.endArray();
  json.key("figures_pending").value(static_cast<std::int64_t>(listFiguresToDoLocked().size()));
  json.key("cases").beginArray();
  for (const CaseRow& row : table_.rows) {
    json.beginObject();
    writeRowFields(json, row);
    json.key("run").value(isFinished(row.status) &&
                          std::binary_search(runs_.begin(), runs_.end(), row.id));
    json.key("figures");
    const auto found = figures_.find(row.id);
    if (!row.figures.empty()) {
      json.values(row.figures);  // stored with the case
    } else if (found != figures_.end() && found->second.hash == row.hash &&
               !found->second.values.empty()) {
      json.values(found->second.values);
    } else {
      json.null();
    }
    json.endObject();
  }
  json.endArray();
  json.endObject();
  return json.take();
}

std::string ResultsService::getChannels(const std::string& id) {
  std::optional<std::vector<ChannelInfo>> channels;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    readCompleteCaseLocked(id, false);  // 404 unless it has a complete run
    channels = readGuardedLocked([&] { return reader_.listChannels(id); });
  }
  if (!channels) throw RequestError(404, "case '" + id + "' has no complete run");
  JsonWriter json;
  writeChannelInfos(json, *channels);
  return json.take();
}

std::string ResultsService::getSeries(const std::string& id,
                                      const std::vector<std::string>& names) {
  if (names.empty()) throw RequestError(400, "name at least one channel: ?channel=NAME");
  if (names.size() > kMaxChannelsPerRequest)
    throw RequestError(
        400, "at most " + std::to_string(kMaxChannelsPerRequest) + " channels per request");
  std::optional<std::vector<Channel>> channels;
  std::string label;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    label = findRowLocked(id).label;
    readCompleteCaseLocked(id, false);
    channels = readGuardedLocked([&] { return reader_.readChannels(id, names); });
    if (!channels) {
      const std::optional<std::vector<std::string>> listed =
          readGuardedLocked([&] { return reader_.listChannelNames(id); });
      const std::vector<std::string> stored = listed.value_or(std::vector<std::string>{});
      for (const std::string& name : names)
        if (std::find(stored.begin(), stored.end(), name) == stored.end())
          throw RequestError(404, "case '" + id + "' has no channel '" + name + "'");
      throw RequestError(404, "case '" + id + "' has no complete run");
    }
  }
  JsonWriter json;
  json.beginObject();
  json.key("id").value(id).key("label").value(label);
  json.key("samples").value(
      static_cast<std::int64_t>(channels->empty() ? 0 : channels->front().values.size()));
  json.key("channels").beginArray();
  for (const Channel& c : *channels) {
    json.beginObject().key("name").value(c.name).key("unit").value(c.unit);
    json.key("description").value(c.description).key("values").values(c.values);
    json.endObject();
  }
  json.endArray();
  json.endObject();
  return json.take();
}

std::string ResultsService::getScene(const std::string& id, const SceneOptions& options) {
  StoredCase stored;
  std::string key;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    const CaseRow& row = findRowLocked(id);
    key = id + '\n' + row.hash + '\n' + std::to_string(options.frames);
    for (auto it = scenes_.begin(); it != scenes_.end(); ++it) {
      if (it->first != key) continue;
      scenes_.splice(scenes_.begin(), scenes_, it);
      return scenes_.front().second;
    }
    stored = readCompleteCaseLocked(id, true);
  }
  std::string scene;
  try {
    scene = writeCaseSceneJson(RunFrames::make(std::move(stored.record), path_.string()), options);
  } catch (const InputError& e) {  // no samples, no pose channels, a model that does not build
    throw RequestError(404, std::string("no 3-D view of case '") + id + "': " + e.what());
  }
  const std::lock_guard lock(mutex_);
  const bool cached = std::any_of(scenes_.begin(), scenes_.end(),
                                  [&](const auto& entry) { return entry.first == key; });
  if (!cached) scenes_.emplace_front(key, scene);  // (unless a request alongside came first)
  if (scenes_.size() > kSceneCacheSize) scenes_.pop_back();
  return scene;
}

std::string ResultsService::getModel(const std::string& id) {
  StoredCase stored;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    stored = readCompleteCaseLocked(id, false);
  }
  const CaseRecord& r = stored.record;
  JsonWriter json;
  json.beginObject();
  writeRowFields(json, r.row);
  json.key("end_time_s").value(r.run.end_time_s);
  json.key("body_weight_N").value(r.run.body_weight_N);
  json.key("rhs_evaluations").value(static_cast<std::int64_t>(r.run.stats.rhs_evaluations));
  json.key("steps").value(static_cast<std::int64_t>(r.run.stats.steps));
  json.key("rejected_steps").value(static_cast<std::int64_t>(r.run.stats.rejected_steps));
  json.key("contact_time_share").value(r.run.stats.contact_time_share);
  json.key("model_toml").value(r.model_toml);
  json.key("overrides_toml").value(r.overrides_toml);
  json.endObject();
  return json.take();
}

std::string ResultsService::getCsv(const std::string& id) {
  StoredCase stored;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    stored = readCompleteCaseLocked(id, true);
  }
  const std::vector<Channel>& channels = stored.record.run.channels;
  std::string out;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (c > 0) out += ',';
    appendCsvText(out, channels[c].name + " [" + channels[c].unit + "]");
  }
  out += '\n';
  const std::size_t samples = stored.record.run.sampleCount();
  for (std::size_t k = 0; k < samples; ++k) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (c > 0) out += ',';
      if (k < channels[c].values.size()) appendCsvNumber(out, channels[c].values[k]);
    }
    out += '\n';
  }
  return out;
}

std::string ResultsService::makeCsvName(const std::string& id) {
  std::string name;
  {
    const std::lock_guard lock(mutex_);
    name = info_.name + "_" + id + ".csv";
  }
  for (char& c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    if (!plain) c = '_';
  }
  return name;
}

std::string ResultsService::getEvaluations() {
  std::optional<StoredTable> table;
  {
    const std::lock_guard lock(mutex_);
    refreshLocked();
    table = readGuardedLocked([this] { return reader_.readEvaluations(); });
  }
  if (!table) throw RequestError(404, path_.filename().string() + " is not an optimisation");
  JsonWriter json;
  json.beginObject();
  json.key("columns").beginArray();
  for (const h5::TableColumn& c : table->columns) {
    const char* type = c.type == h5::ColumnType::String    ? "text"
                       : c.type == h5::ColumnType::Float64 ? "number"
                                                           : "integer";
    json.beginObject().key("name").value(c.name).key("type").value(type).endObject();
  }
  json.endArray();
  json.key("rows").beginArray();
  for (const h5::TableRow& row : table->rows) {
    json.beginArray();
    for (const h5::Cell& cell : row) {
      if (const auto* i = std::get_if<std::int64_t>(&cell)) {
        json.value(*i);
      } else if (const auto* d = std::get_if<double>(&cell)) {
        json.value(*d);
      } else {
        json.value(std::get<std::string>(cell));
      }
    }
    json.endArray();
  }
  json.endArray();
  json.endObject();
  return json.take();
}

std::vector<const CaseRow*> ResultsService::listFiguresToDoLocked() const {
  std::vector<const CaseRow*> todo;
  for (const CaseRow& row : table_.rows) {
    if (!isFinished(row.status) || !row.figures.empty() ||
        !std::binary_search(runs_.begin(), runs_.end(), row.id))
      continue;
    const auto found = figures_.find(row.id);
    if (found == figures_.end() || found->second.hash != row.hash) todo.push_back(&row);
  }
  return todo;
}

void ResultsService::runFiguresWorker() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const std::vector<const CaseRow*> todo = listFiguresToDoLocked();
    if (todo.empty()) {
      figures_changed_.notify_all();  // waitForFigures
      figures_changed_.wait(lock);
      continue;
    }
    // The pointers stay valid while the lock is held; copy what the reads need.
    std::vector<std::tuple<std::string, std::string, bool>> cases;
    for (const CaseRow* row : todo)
      cases.emplace_back(row->id, row->hash, row->status == CaseStatus::Completed);
    for (const auto& [id, hash, completed] : cases) {
      if (stopping_) return;
      Figures figures{hash, {}};
      RunResult run;
      bool read = false;
      try {
        std::tie(read, run) = readGuardedLocked([&, id = id] {
          std::vector<std::string> names;
          for (const std::string& name :
               reader_.listChannelNames(id).value_or(std::vector<std::string>{}))
            for (const std::string& wanted : listCaseFigureChannels())
              if (name == wanted) names.push_back(name);
          // time first: the sample count is the first channel's
          std::stable_partition(names.begin(), names.end(),
                                [](const std::string& n) { return n == "time"; });
          RunResult figure_channels;
          const std::optional<StoredCase> stored = reader_.readCase(id, false);
          if (!stored) return std::pair{false, figure_channels};
          figure_channels.body_weight_N = stored->record.run.body_weight_N;
          figure_channels.channels =
              reader_.readChannels(id, names).value_or(std::vector<Channel>{});
          return std::pair{true, figure_channels};
        });
      } catch (const std::exception&) {
        read = false;  // the writer was between flushes: tried again after the next reopen
      }
      lock.unlock();
      if (read) figures.values = calcCaseFigures(run, completed);
      lock.lock();
      figures_[id] = std::move(figures);
    }
  }
}

void ResultsService::waitForFigures() {
  std::unique_lock lock(mutex_);
  figures_changed_.wait(lock, [&] { return stopping_ || listFiguresToDoLocked().empty(); });
}

int ResultsService::countOpenings() {
  const std::lock_guard lock(mutex_);
  return openings_;
}

}  // namespace tkasim::study
