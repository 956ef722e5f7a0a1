#include "study/store/results_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "engine/common/input_error.hpp"
#include "engine/model/model_registry.hpp"
#include "study/build_info.hpp"
#include "study/store/case_columns.hpp"
#include "study/store/case_figures.hpp"
#include "study/store/channel_catalogue.hpp"
#include "study/store/hdf5_table.hpp"
#include "study/store/results_guard.hpp"

namespace tkasim::study {
namespace {

constexpr const char* kFormatName = "tkasim-results";
constexpr std::int64_t kFormatVersion = 1;

constexpr const char* kCaseTable = "/cases";

// Fixed leading columns of /cases; the varied parameters follow.
const std::vector<h5::TableColumn> kFixedColumns = {
    {"index", h5::ColumnType::Int32},        {"id", h5::ColumnType::String},
    {"label", h5::ColumnType::String},       {"hash", h5::ColumnType::String},
    {"status", h5::ColumnType::String},      {"message", h5::ColumnType::String},
    {"wall_time_s", h5::ColumnType::Float64}};

std::string groupPath(const std::string& id) {
  return "/runs/" + id;
}

void checkName(const std::string& name, const std::string& what) {
  TKASIM_DEMAND(!name.empty());
  if (name.find('/') != std::string::npos || name == "." || name == "..") {
    throw std::logic_error("results: " + what + " name '" + name + "' cannot be an HDF5 link name");
  }
}

bool isFigureName(const std::string& name) {
  for (const CaseFigure& figure : listCaseFigures())
    if (figure.name == name) return true;
  return false;
}

// The columns of /cases: the fixed ones, one per varied parameter, then (in files written since
// /cases held them) one per summary figure of the case's run (case_figures.hpp).
std::vector<h5::TableColumn> makeCaseColumns(const std::vector<ParamColumn>& params,
                                             bool with_figures = true) {
  std::vector<h5::TableColumn> columns = kFixedColumns;
  std::set<std::string> names;
  for (const h5::TableColumn& column : columns) names.insert(column.name);
  for (const ParamColumn& param : params) {
    if (!names.insert(param.key).second || isFigureName(param.key)) {
      throw std::logic_error("results: /cases column '" + param.key + "' appears twice");
    }
    columns.push_back({param.key, param.type == ParamColumn::Type::Number
                                      ? h5::ColumnType::Float64
                                      : h5::ColumnType::String});
  }
  if (with_figures) {
    for (const CaseFigure& figure : listCaseFigures())
      columns.push_back({figure.name, h5::ColumnType::Float64});
  }
  return columns;
}

h5::TableRow makeCaseCells(const CaseRow& row, const std::vector<ParamColumn>& params) {
  TKASIM_DEMAND(row.params.size() == params.size());
  TKASIM_DEMAND(row.figures.empty() || row.figures.size() == listCaseFigures().size());
  h5::TableRow cells = {std::int64_t{row.index},           row.id,      row.label,      row.hash,
                        std::string(toString(row.status)), row.message, row.wall_time_s};
  for (std::size_t c = 0; c < params.size(); ++c) {
    if (params[c].type == ParamColumn::Type::Number) {
      TKASIM_DEMAND(std::holds_alternative<double>(row.params[c]));
      cells.emplace_back(std::get<double>(row.params[c]));
    } else {
      TKASIM_DEMAND(std::holds_alternative<std::string>(row.params[c]));
      cells.emplace_back(std::get<std::string>(row.params[c]));
    }
  }
  for (std::size_t f = 0; f < listCaseFigures().size(); ++f)
    cells.emplace_back(row.figures.empty() ? std::numeric_limits<double>::quiet_NaN()
                                           : row.figures[f]);
  return cells;
}

// Whether /cases holds the summary-figure columns (every one of them).
bool hasFigureColumns(hid_t file) {
  std::set<std::string> names;
  for (const h5::TableColumn& column : h5::readTableColumns(file, kCaseTable))
    if (column.type == h5::ColumnType::Float64) names.insert(column.name);
  for (const CaseFigure& figure : listCaseFigures())
    if (names.count(figure.name) == 0) return false;
  return true;
}

// /case_columns rows of the fixed columns and of the figures.
std::vector<CaseColumnInfo> listFixedColumnInfo() {
  const auto info = [](const char* name, const char* unit, const char* description) {
    CaseColumnInfo c;
    c.name = name;
    c.role = "case";
    c.unit = unit;
    c.description = description;
    return c;
  };
  return {info("index", "", "position of the case in the study's expansion"),
          info("id", "", "the case's group in /runs"),
          info("label", "", "the varied values in words"),
          info("hash", "", "SHA-256 of the case's resolved model (what --resume compares)"),
          info("status", "", "pending, completed, failed or how the run ended"),
          info("message", "", "why a case did not complete, or what could not be measured"),
          info("wall_time_s", "s", "wall-clock time of the case's run")};
}

std::vector<CaseColumnInfo> listFigureColumnInfo() {
  std::vector<CaseColumnInfo> columns;
  for (const CaseFigure& figure : listCaseFigures()) {
    CaseColumnInfo c;
    c.name = figure.name;
    c.role = "figure";
    c.unit = figure.unit;
    c.description = figure.description + " (after the settling hold, t >= 0)";
    columns.push_back(std::move(c));
  }
  return columns;
}

// A varied model key's row: its unit and description from the model registry.
CaseColumnInfo makeParameterInfo(const ParamColumn& column) {
  CaseColumnInfo c;
  c.name = column.key;
  c.role = "parameter";
  if (const FieldInfo* field = findModelField(column.key)) {
    c.unit = field->unit;
    c.description = field->doc;
  }
  return c;
}

}  // namespace

// The varied-parameter columns of /cases, after checking its fixed columns.
std::vector<ParamColumn> readColumns(hid_t file) {
  const std::vector<h5::TableColumn> columns = h5::readTableColumns(file, kCaseTable);
  std::vector<ParamColumn> params;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const h5::TableColumn& column = columns[k];
    if (k < kFixedColumns.size()) {
      if (column != kFixedColumns[k]) {
        throw InputError(
            "/cases field " + std::to_string(k) + " is '" + column.name + "', expected '" +
            kFixedColumns[k].name + "' (" +
            (kFixedColumns[k].type == h5::ColumnType::String ? "a string" : "a number") + ")");
      }
    } else if (column.type == h5::ColumnType::Float64 && isFigureName(column.name)) {
      continue;  // a summary figure, not a parameter
    } else if (column.type == h5::ColumnType::Float64) {
      params.push_back({column.name, ParamColumn::Type::Number});
    } else if (column.type == h5::ColumnType::String) {
      params.push_back({column.name, ParamColumn::Type::Text});
    } else {
      throw InputError("/cases column '" + column.name + "' is neither float64 nor string");
    }
  }
  if (columns.size() < kFixedColumns.size()) {
    throw InputError("/cases has " + std::to_string(columns.size()) +
                     " fields, expected at least " + std::to_string(kFixedColumns.size()));
  }
  return params;
}

std::vector<CaseRow> readRows(hid_t file, const std::vector<ParamColumn>& params) {
  std::vector<CaseRow> rows;
  const bool with_figures = hasFigureColumns(file);
  for (const h5::TableRow& cells :
       h5::readTableRows(file, kCaseTable, makeCaseColumns(params, with_figures))) {
    CaseRow row;
    row.index = static_cast<int>(std::get<std::int64_t>(cells[0]));
    row.id = std::get<std::string>(cells[1]);
    row.label = std::get<std::string>(cells[2]);
    row.hash = std::get<std::string>(cells[3]);
    const std::string& status = std::get<std::string>(cells[4]);
    row.status = status.empty() ? CaseStatus::Pending : parseCaseStatus(status);
    row.message = std::get<std::string>(cells[5]);
    row.wall_time_s = std::get<double>(cells[6]);
    for (std::size_t c = 0; c < params.size(); ++c) {
      const h5::Cell& cell = cells[kFixedColumns.size() + c];
      if (params[c].type == ParamColumn::Type::Number) {
        row.params.emplace_back(std::get<double>(cell));
      } else {
        row.params.emplace_back(std::get<std::string>(cell));
      }
    }
    if (with_figures) {
      for (std::size_t f = 0; f < listCaseFigures().size(); ++f)
        row.figures.push_back(std::get<double>(cells[kFixedColumns.size() + params.size() + f]));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

// Creates the dataset with its filters declared and stores the chunks as they were encoded.
void writeSeries(hid_t series_group, const Channel& channel, const EncodedSeries& encoded) {
  checkName(channel.name, "channel");
  const hsize_t size = channel.values.size();
  TKASIM_DEMAND(encoded.chunks.size() * encoded.chunk_samples >= size);
  h5::Handle space = h5::takeSpace(H5Screate_simple(1, &size, nullptr), "series space");
  h5::Handle plist = h5::takePlist(H5Pcreate(H5P_DATASET_CREATE), "series properties");
  const hsize_t chunk = encoded.chunk_samples;
  h5::check(H5Pset_chunk(plist.get(), 1, &chunk), "set chunk");
  h5::check(H5Pset_shuffle(plist.get()), "set shuffle");
  h5::check(H5Pset_deflate(plist.get(), kSeriesGzipLevel), "set gzip");
  h5::Handle dataset =
      h5::takeDataset(H5Dcreate2(series_group, channel.name.c_str(), H5T_IEEE_F64LE, space.get(),
                                 H5P_DEFAULT, plist.get(), H5P_DEFAULT),
                      "create series " + channel.name);
  for (std::size_t c = 0; c < encoded.chunks.size(); ++c) {
    const hsize_t offset = c * chunk;
    const std::vector<std::uint8_t>& bytes = encoded.chunks[c];
    h5::check(H5Dwrite_chunk(dataset.get(), H5P_DEFAULT, 0, &offset, bytes.size(), bytes.data()),
              "write series " + channel.name);
  }
  h5::writeAttribute(dataset.get(), "unit", channel.unit);  // the description: in /channels
}

}  // namespace

namespace {

// Deflate's largest compression ratio (a zlib stream of a long run of one byte value is about
// 1/1032 of its input; zlib's technical notes), with room for the stream's own header.
constexpr double kMaxDeflateRatio = 1100.0;

// The sample count of the series dataset, after checking that it is a one-dimensional float64
// dataset of at most kMaxSeriesSamples whose chunks are at most kMaxSeriesChunkSamples and whose
// stored bytes can hold that many samples (a damaged or crafted header cannot make the reader
// allocate more than the file backs).
hsize_t checkedSeriesSize(hid_t dataset, const std::string& name) {
  h5::Handle space = h5::takeSpace(H5Dget_space(dataset), "series space");
  if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE ||
      H5Sget_simple_extent_ndims(space.get()) != 1) {
    h5::failObject(dataset, "series '" + name + "' is not one-dimensional");
  }
  hsize_t size = 0;
  h5::check(H5Sget_simple_extent_dims(space.get(), &size, nullptr), "series size");
  if (size > kMaxSeriesSamples) {
    h5::failObject(dataset, "series '" + name + "' declares " + std::to_string(size) +
                                " samples, more than a reader accepts (" +
                                std::to_string(kMaxSeriesSamples) + ")");
  }
  h5::Handle type = h5::takeType(H5Dget_type(dataset), "series type");
  if (H5Tget_class(type.get()) != H5T_FLOAT || H5Tget_size(type.get()) != sizeof(double)) {
    h5::failObject(dataset, "series '" + name + "' is not float64");
  }
  h5::Handle plist = h5::takePlist(H5Dget_create_plist(dataset), "series properties");
  bool deflated = false;
  if (H5Pget_layout(plist.get()) == H5D_CHUNKED) {
    hsize_t chunk = 0;
    if (H5Pget_chunk(plist.get(), 1, &chunk) != 1 || chunk == 0 || chunk > kMaxSeriesChunkSamples) {
      h5::failObject(dataset, "series '" + name + "' has chunks of " + std::to_string(chunk) +
                                  " samples (at most " + std::to_string(kMaxSeriesChunkSamples) +
                                  ")");
    }
    const int filters = H5Pget_nfilters(plist.get());
    for (int k = 0; k < filters; ++k) {
      unsigned flags = 0;
      std::size_t count = 0;
      unsigned config = 0;
      const H5Z_filter_t filter = H5Pget_filter2(plist.get(), static_cast<unsigned>(k), &flags,
                                                 &count, nullptr, 0, nullptr, &config);
      if (filter == H5Z_FILTER_DEFLATE) deflated = true;
    }
  }
  const double stored = static_cast<double>(H5Dget_storage_size(dataset));
  const double needed = static_cast<double>(size) * sizeof(double);
  if (size > 0 && needed > (deflated ? kMaxDeflateRatio : 1.0) * stored) {
    h5::failObject(dataset, "series '" + name + "' declares " + std::to_string(size) +
                                " samples but stores only " +
                                std::to_string(static_cast<long long>(stored)) + " bytes");
  }
  return size;
}

}  // namespace

Channel readSeries(hid_t series_group, const std::string& name) {
  h5::Handle dataset =
      h5::takeDataset(H5Dopen2(series_group, name.c_str(), H5P_DEFAULT), "open series " + name);
  const hsize_t size = checkedSeriesSize(dataset.get(), name);
  Channel channel;
  channel.name = name;
  channel.unit = h5::readStringAttribute(dataset.get(), "unit");
  // Files before /channels: an attribute per dataset; else fillChannelDescriptions adds it.
  if (h5::hasAttribute(dataset.get(), "description")) {
    channel.description = h5::readStringAttribute(dataset.get(), "description");
  }
  channel.values.resize(size);
  if (size > 0) {
    h5::check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                      channel.values.data()),
              "read series " + name);
  }
  return channel;
}

void requireEqualSeriesLengths(const std::vector<Channel>& channels, hid_t series_group) {
  for (const Channel& channel : channels) {
    if (channel.values.size() != channels.front().values.size()) {
      h5::failObject(series_group, "series '" + channel.name + "' has " +
                                       std::to_string(channel.values.size()) + " samples, '" +
                                       channels.front().name + "' " +
                                       std::to_string(channels.front().values.size()));
    }
  }
}

StoredCase readCase(hid_t runs, const std::string& id, bool with_series) {
  h5::Handle group = h5::takeGroup(H5Gopen2(runs, id.c_str(), H5P_DEFAULT), "open run " + id);
  return readCaseGroup(group.get(), id, with_series);
}

StoredCase readCaseGroup(hid_t g, const std::string& id, bool with_series) {
  StoredCase stored;
  stored.record.row.id = id;
  stored.complete = h5::hasAttribute(g, "complete") && h5::readIntAttribute(g, "complete") == 1;
  if (!stored.complete) return stored;  // half-written: nothing in it is to be trusted
  CaseRecord& record = stored.record;
  record.row.label = h5::readStringAttribute(g, "label");
  record.row.hash = h5::readStringAttribute(g, "hash");
  record.row.status = parseCaseStatus(h5::readStringAttribute(g, "status"));
  record.row.message = h5::readStringAttribute(g, "message");
  record.row.wall_time_s = h5::readDoubleAttribute(g, "wall_time_s");
  RunResult& run = record.run;
  if (const auto run_status = record.row.status.run()) run.status = *run_status;
  run.message = record.row.message;
  run.end_time_s = h5::readDoubleAttribute(g, "end_time_s");
  run.body_weight_N = h5::readDoubleAttribute(g, "body_weight_N");
  run.stats.wall_time_s = record.row.wall_time_s;
  run.stats.rhs_evaluations = h5::readIntAttribute(g, "rhs_evaluations");
  run.stats.steps = h5::readIntAttribute(g, "steps");
  run.stats.rejected_steps = h5::readIntAttribute(g, "rejected_steps");
  run.stats.contact_time_share = h5::readDoubleAttribute(g, "contact_time_share");
  record.model_toml = h5::readStringDataset(g, "model_toml");
  record.overrides_toml = h5::readStringDataset(g, "overrides_toml");
  if (with_series) {
    h5::Handle series = h5::takeGroup(H5Gopen2(g, "series", H5P_DEFAULT), "open series of " + id);
    for (const std::string& name : h5::listLinks(series.get())) {
      run.channels.push_back(readSeries(series.get(), name));
    }
    requireEqualSeriesLengths(run.channels, series.get());
    fillChannelDescriptions(g, run.channels);
  }
  return stored;
}

void requireResultsFormat(hid_t file, const std::filesystem::path& path) {
  const std::string where = path.string();
  if (!h5::hasAttribute(file, "format") || h5::readStringAttribute(file, "format") != kFormatName) {
    throw InputError("not a tkasim results file (no format = \"tkasim-results\" attribute)", where);
  }
  const std::int64_t version = h5::readIntAttribute(file, "format_version");
  if (version != kFormatVersion) {
    throw InputError("results format version " + std::to_string(version) +
                         " is not supported (this tkasim reads version " +
                         std::to_string(kFormatVersion) + ")",
                     where);
  }
}

FileInfo readInfo(hid_t file) {
  FileInfo info;
  info.kind = h5::readStringAttribute(file, "kind");
  info.name = h5::readStringAttribute(file, "name");
  info.engine_version = h5::readStringAttribute(file, "engine_version");
  info.git_commit = h5::readStringAttribute(file, "git_commit");
  if (h5::hasAttribute(file, "git_dirty")) {
    info.git_dirty = static_cast<int>(h5::readIntAttribute(file, "git_dirty"));
  }
  info.host = h5::readStringAttribute(file, "host");
  info.started_utc = h5::readStringAttribute(file, "started_utc");
  info.resumed_utc = h5::readStringAttribute(file, "resumed_utc");
  info.finished_utc = h5::readStringAttribute(file, "finished_utc");
  return info;
}

Provenance readProvenance(hid_t file) {
  h5::Handle group = h5::takeGroup(H5Gopen2(file, "/provenance", H5P_DEFAULT), "open /provenance");
  Provenance provenance;
  provenance.input_toml = h5::readStringDataset(group.get(), "input_toml");
  provenance.base_model_toml = h5::readStringDataset(group.get(), "base_model_toml");
  provenance.input_path = h5::readStringAttribute(group.get(), "input_path");
  provenance.command_line = h5::readStringAttribute(group.get(), "command_line");
  return provenance;
}

std::string formatUtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

FileInfo makeFileInfo(std::string kind, std::string name) {
  FileInfo info;
  info.kind = std::move(kind);
  info.name = std::move(name);
  info.engine_version = TKASIM_VERSION;
  info.git_commit = getBuildGitCommit();
  info.git_dirty = getBuildGitDirty();
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) info.host = host.data();
  info.started_utc = formatUtcNow();
  return info;
}

std::filesystem::path journalPath(const std::filesystem::path& file) {
  return file.string() + ".journal";
}

namespace {

haddr_t objectAddress(hid_t object) {
  H5O_info_t info{};
  h5::check(H5Oget_info2(object, &info, H5O_INFO_BASIC), "object address");
  return info.addr;
}

std::string journalCaseLine(haddr_t address, const std::string& hash, const std::string& id) {
  return "case\t" + std::to_string(address) + "\t" + hash + "\t" + id;
}

}  // namespace

ResultsFile::ResultsFile(std::filesystem::path path, h5::Handle file)
    : path_(std::move(path)), file_(std::move(file)) {
  const std::filesystem::path journal_path = journalPath(path_);
  std::FILE* journal_file = std::fopen(journal_path.c_str(), "w");
  if (journal_file == nullptr) {
    throw InputError("cannot create the journal " + journal_path.string() + ": " +
                     std::strerror(errno));
  }
  journal_.reset(journal_file, std::fclose);
  journal("tkasim-results-journal 1");
}

void ResultsFile::journal(const std::string& line) {
  TKASIM_DEMAND(journal_ != nullptr);
  if (std::fputs((line + "\n").c_str(), journal_.get()) < 0 || std::fflush(journal_.get()) != 0 ||
      fdatasync(fileno(journal_.get())) != 0) {
    throw std::runtime_error("cannot write the journal " + journalPath(path_).string() + ": " +
                             std::strerror(errno));
  }
}

namespace {

// File access of a writer: HDF5's 1.8 file format (H5Pset_libver_bounds(V18, V18)): superblock
// version 2, version-2 object headers and new-style groups (fractal heaps and version-2
// B-trees), each with a checksum that HDF5 checks when it reads them, so that a damaged header
// or link index is refused ("incorrect metadata checksum") instead of decoded; readable by any
// HDF5 >= 1.8 and by h5py. Files in the earliest format (tkasim before issue 19) stay readable
// and are extended in their own format. Not the 1.10 format (V110): its superblock marks the
// file open for writing until it is closed, and HDF5 then refuses to open a file whose writer
// was killed (no `--resume`, no repair, no reader) until `h5clear -s` clears the mark, and
// refuses every reader of a running study. What stays unchecked in the 1.8 format: the global
// heap (variable-length strings) and the version-1 B-trees of chunk indexes (results_guard.hpp).
h5::Handle makeWriterAccess() {
  h5::Handle access = h5::takePlist(H5Pcreate(H5P_FILE_ACCESS), "file access properties");
  h5::check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_V18),
            "set the file format (HDF5 1.8)");
  return access;
}

// Whether the file is in the 1.8 format or later (superblock version >= 2): an older file is
// extended in its own format.
bool hasChecksummedFormat(hid_t file) {
  H5F_info2_t info;
  h5::check(H5Fget_info2(file, &info), "file information");
  return info.super.version >= 2;
}

}  // namespace

ResultsFile ResultsFile::create(const std::filesystem::path& path, const FileInfo& info,
                                const Provenance& provenance) {
  h5::silenceErrorPrinting();
  h5::Handle creation = h5::takePlist(H5Pcreate(H5P_FILE_CREATE), "file creation properties");
  // Chunk index nodes of 2K = 4 entries: small for the many one-chunk series of a file, and a
  // B-tree of logarithmic height. K = 1 (2 entries) makes HDF5 1.10's v1 B-tree one level deeper
  // per chunk past the second, and a dataset of more than 256 chunks cannot be written ("unable
  // to encode node level"): a /cases of more than 16,384 rows (256 chunks of 64) failed.
  h5::check(H5Pset_istore_k(creation.get(), 2), "set chunk index node size");
  const h5::Handle access = makeWriterAccess();
  h5::Handle file =
      h5::takeFile(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()),
                   "create " + path.string());
  ResultsFile results(path, std::move(file));
  const hid_t f = results.file_.get();
  h5::writeAttribute(f, "format", std::string(kFormatName));
  h5::writeAttribute(f, "format_version", kFormatVersion);
  results.writeInfo(info);
  h5::takeGroup(H5Gcreate2(f, "/provenance", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create /provenance");
  results.writeProvenance(provenance);
  h5::takeGroup(H5Gcreate2(f, "/runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /runs");
  results.writeCaseTable({}, {});
  return results;
}

ResultsFile ResultsFile::openForUpdate(const std::filesystem::path& path) {
  h5::silenceErrorPrinting();
  h5::Handle file;
  try {
    file = h5::takeFile(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path.string());
    if (hasChecksummedFormat(file.get())) {  // new objects in the 1.8 format too
      file.reset();
      const h5::Handle access = makeWriterAccess();
      file =
          h5::takeFile(H5Fopen(path.c_str(), H5F_ACC_RDWR, access.get()), "open " + path.string());
    }
  } catch (const std::runtime_error& error) {
    throw InputError(std::string("cannot open the results file: ") + error.what(), path.string());
  }
  requireResultsFormat(file.get(), path);
  std::vector<ParamColumn> columns = readColumns(file.get());
  // The new journal starts with every complete case the file holds (read before the old journal
  // is replaced: a file that cannot be read keeps its journal for repairResultsFile).
  std::vector<std::string> stored;
  h5::Handle runs = h5::takeGroup(H5Gopen2(file.get(), "/runs", H5P_DEFAULT), "open /runs");
  for (const std::string& id : h5::listLinks(runs.get())) {
    h5::Handle group = h5::takeGroup(H5Gopen2(runs.get(), id.c_str(), H5P_DEFAULT), "open " + id);
    if (!h5::hasAttribute(group.get(), "complete") ||
        h5::readIntAttribute(group.get(), "complete") != 1) {
      continue;
    }
    stored.push_back(journalCaseLine(objectAddress(group.get()),
                                     h5::readStringAttribute(group.get(), "hash"), id));
  }
  runs.reset();
  ResultsFile results(path, std::move(file));
  results.columns_ = std::move(columns);
  results.catalogued_channels_ = readChannelCatalogue(results.file_.get());
  for (const std::string& line : stored) results.journal(line);
  return results;
}

void ResultsFile::writeInfo(const FileInfo& info) {
  const hid_t f = file_.get();
  h5::writeAttribute(f, "kind", info.kind);
  h5::writeAttribute(f, "name", info.name);
  h5::writeAttribute(f, "engine_version", info.engine_version);
  h5::writeAttribute(f, "git_commit", info.git_commit);
  h5::writeAttribute(f, "git_dirty", static_cast<std::int64_t>(info.git_dirty));
  h5::writeAttribute(f, "host", info.host);
  h5::writeAttribute(f, "started_utc", info.started_utc);
  h5::writeAttribute(f, "resumed_utc", info.resumed_utc);
  h5::writeAttribute(f, "finished_utc", info.finished_utc);
  flush();
}

void ResultsFile::writeProvenance(const Provenance& provenance) {
  h5::Handle group =
      h5::takeGroup(H5Gopen2(file_.get(), "/provenance", H5P_DEFAULT), "open /provenance");
  h5::writeStringDataset(group.get(), "input_toml", provenance.input_toml);
  h5::writeStringDataset(group.get(), "base_model_toml", provenance.base_model_toml);
  h5::writeAttribute(group.get(), "input_path", provenance.input_path);
  h5::writeAttribute(group.get(), "command_line", provenance.command_line);
  flush();
}

void ResultsFile::writeCaseTable(const std::vector<ParamColumn>& columns,
                                 const std::vector<CaseRow>& rows,
                                 const std::vector<CaseColumnInfo>& column_info) {
  const hid_t f = file_.get();
  if (h5::hasLink(f, kCaseTable)) {
    h5::check(H5Ldelete(f, kCaseTable, H5P_DEFAULT), "delete /cases");
    flush();  // before any reuse of the freed space (see removeCase)
  }
  h5::createTable(f, kCaseTable, makeCaseColumns(columns), {});
  columns_ = columns;
  // A block of rows at a time: the cells of a row take ~1.3 KB in memory (a study of 10^6 cases
  // would need 1.3 GB at once).
  constexpr std::size_t kRowsPerWrite = 4096;
  for (std::size_t first = 0; first < rows.size(); first += kRowsPerWrite) {
    TKASIM_DEMAND(rows[first].index == static_cast<int>(first));
    writeRows(std::span<const CaseRow>(rows).subspan(first,
                                                     std::min(kRowsPerWrite, rows.size() - first)));
  }
  std::vector<CaseColumnInfo> info = listFixedColumnInfo();
  if (column_info.empty()) {
    for (const ParamColumn& column : columns) info.push_back(makeParameterInfo(column));
  } else {
    TKASIM_DEMAND(column_info.size() == columns.size());
    info.insert(info.end(), column_info.begin(), column_info.end());
  }
  for (CaseColumnInfo& figure : listFigureColumnInfo()) info.push_back(std::move(figure));
  writeCaseColumns(f, info);
  flush();
}

void ResultsFile::writeCaseRow(const CaseRow& row, std::optional<std::size_t> row_position) {
  TKASIM_DEMAND(row.index >= 0);
  const std::uint64_t position = row_position.value_or(static_cast<std::size_t>(row.index));
  h5::writeTableRows(file_.get(), kCaseTable, makeCaseColumns(columns_), position,
                     {makeCaseCells(row, columns_)});
  flush();
}

void ResultsFile::writeCaseRows(std::span<const CaseRow> rows) {
  writeRows(rows);
  flush();
}

void ResultsFile::writeRows(std::span<const CaseRow> rows) {
  if (rows.empty()) return;
  std::vector<h5::TableRow> cells;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    TKASIM_DEMAND(rows[r].index == rows[0].index + static_cast<int>(r));
    cells.push_back(makeCaseCells(rows[r], columns_));
  }
  h5::writeTableRows(file_.get(), kCaseTable, makeCaseColumns(columns_),
                     static_cast<std::uint64_t>(rows[0].index), cells);
}

void ResultsFile::writeCase(const CaseRecord& record, std::optional<std::size_t> position) {
  writeRunGroup(record);
  CaseRow row = record.row;
  if (row.figures.empty())
    row.figures = calcCaseFigures(record.run, row.status == CaseStatus::Completed);
  writeCaseRow(row, position);
}

void ResultsFile::writeRunGroup(const CaseRecord& record) {
  const CaseRow& row = record.row;
  checkName(row.id, "case id");
  const RunResult& run = record.run;
  for (const Channel& channel : run.channels) {
    TKASIM_DEMAND(channel.values.size() == run.sampleCount());
  }
  removeCase(row.id);
  const std::string path = groupPath(row.id);
  h5::Handle group =
      h5::takeGroup(H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "create " + path);
  const hid_t g = group.get();
  h5::writeAttribute(g, "id", row.id);
  h5::writeAttribute(g, "label", row.label);
  h5::writeAttribute(g, "hash", row.hash);
  h5::writeAttribute(g, "status", std::string(toString(row.status)));
  h5::writeAttribute(g, "message", row.message);
  h5::writeAttribute(g, "wall_time_s", row.wall_time_s);
  h5::writeAttribute(g, "end_time_s", run.end_time_s);
  h5::writeAttribute(g, "body_weight_N", run.body_weight_N);
  h5::writeAttribute(g, "rhs_evaluations", static_cast<std::int64_t>(run.stats.rhs_evaluations));
  h5::writeAttribute(g, "steps", static_cast<std::int64_t>(run.stats.steps));
  h5::writeAttribute(g, "rejected_steps", static_cast<std::int64_t>(run.stats.rejected_steps));
  h5::writeAttribute(g, "contact_time_share", run.stats.contact_time_share);
  h5::writeStringDataset(g, "model_toml", record.model_toml);
  h5::writeStringDataset(g, "overrides_toml", record.overrides_toml);
  {
    h5::Handle plist = h5::takePlist(H5Pcreate(H5P_GROUP_CREATE), "series group properties");
    h5::check(
        H5Pset_link_creation_order(plist.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "track series order");
    h5::Handle series = h5::takeGroup(
        H5Gcreate2(g, "series", H5P_DEFAULT, plist.get(), H5P_DEFAULT), "create series group");
    const std::vector<EncodedSeries> encoded_here =
        record.encoded_series.empty() ? encodeChannels(run.channels) : std::vector<EncodedSeries>{};
    const std::vector<EncodedSeries>& encoded =
        record.encoded_series.empty() ? encoded_here : record.encoded_series;
    TKASIM_DEMAND(encoded.size() == run.channels.size());
    for (std::size_t c = 0; c < run.channels.size(); ++c) {
      writeSeries(series.get(), run.channels[c], encoded[c]);
    }
  }
  appendChannelCatalogue(file_.get(), run.channels, catalogued_channels_);
  h5::writeAttribute(g, "complete", std::int64_t{1});  // last: the group is whole
  const haddr_t address = objectAddress(g);
  group.reset();
  flush();
  journal(journalCaseLine(address, row.hash, row.id));
}

void ResultsFile::removeCase(const std::string& id) {
  const std::string path = groupPath(id);
  if (!h5::hasLink(file_.get(), path)) return;
  journal("removed\t" + id);
  h5::check(H5Ldelete(file_.get(), path.c_str(), H5P_DEFAULT), "delete " + path);
  // Flush at once: HDF5 may reuse the freed space for the next raw data, and the file on disk
  // must not point into it any more by then.
  flush();
}

void ResultsFile::flush() {
  if (file_.valid()) h5::check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), "flush " + path_.string());
}

void ResultsFile::abandon() {
  file_.release();
  journal_.reset();
}

void ResultsFile::close() {
  if (!file_.valid()) return;
  flush();
  h5::check(H5Fclose(file_.release()), "close " + path_.string());
  journal_.reset();
  std::error_code ignored;
  std::filesystem::remove(journalPath(path_), ignored);
}

RunResult readStoredRun(hid_t file, const std::string& id,
                        const std::vector<std::string>& channels) {
  h5::Handle runs = h5::takeGroup(H5Gopen2(file, "/runs", H5P_DEFAULT), "open /runs");
  if (!h5::hasLink(runs.get(), id)) throw InputError("the results file has no run " + id);
  StoredCase stored = readCase(runs.get(), id, false);
  if (!stored.complete) throw InputError("the run " + id + " is half-written");
  h5::Handle group = h5::takeGroup(H5Gopen2(runs.get(), id.c_str(), H5P_DEFAULT), "open " + id);
  h5::Handle series =
      h5::takeGroup(H5Gopen2(group.get(), "series", H5P_DEFAULT), "open series of " + id);
  for (const std::string& name : channels) {
    if (h5::hasLink(series.get(), name)) {
      stored.record.run.channels.push_back(readSeries(series.get(), name));
    }
  }
  fillChannelDescriptions(file, stored.record.run.channels);
  return std::move(stored.record.run);
}

namespace {

ResultsContents readResultsFileHere(const std::filesystem::path& path, bool with_series);

}  // namespace

ResultsContents readResultsFile(const std::filesystem::path& path, bool with_series) {
  readInChildFirst(path, [&] { readResultsFileHere(path, with_series); });
  return readResultsFileHere(path, with_series);
}

namespace {

ResultsContents readResultsFileHere(const std::filesystem::path& path, bool with_series) {
  h5::silenceErrorPrinting();
  h5::Handle file;
  try {
    file =
        h5::takeFile(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path.string());
  } catch (const std::runtime_error& error) {
    throw InputError(std::string("cannot open the results file: ") + error.what(), path.string());
  }
  const hid_t f = file.get();
  requireResultsFormat(f, path);
  ResultsContents contents;
  contents.format_version = static_cast<int>(h5::readIntAttribute(f, "format_version"));
  contents.info = readInfo(f);
  contents.provenance = readProvenance(f);
  contents.columns = readColumns(f);
  contents.rows = readRows(f, contents.columns);
  h5::Handle runs = h5::takeGroup(H5Gopen2(f, "/runs", H5P_DEFAULT), "open /runs");
  for (const std::string& id : h5::listLinks(runs.get())) {
    contents.cases.emplace(id, readCase(runs.get(), id, with_series));
  }
  for (const CaseRow& row : contents.rows) {
    const auto found = contents.cases.find(row.id);
    if (found == contents.cases.end() || !found->second.complete) continue;
    found->second.record.row.index = row.index;
    found->second.record.row.params = row.params;
    found->second.record.row.figures = row.figures;
  }
  return contents;
}

}  // namespace

}  // namespace tkasim::study
