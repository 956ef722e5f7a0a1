#include "study/sweep/resolved_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "engine/common/input_error.hpp"
#include "engine/common/key_suggestion.hpp"
#include "engine/common/toml_reader.hpp"
#include "engine/common/toml_writer.hpp"

namespace tkasim::study {
namespace {

ParamValue makeParamValue(const toml::node& node, ParamColumn::Type type) {
  if (type == ParamColumn::Type::Number) {
    return isNumber(node) ? toDouble(node) : std::numeric_limits<double>::quiet_NaN();
  }
  return formatPlainValue(node);
}

// A value in the type of its column: a number in a text column as its text, text in a number
// column (a parameter this case's model does not have) as NaN.
ParamValue conform(ParamValue value, ParamColumn::Type type) {
  if (type == ParamColumn::Type::Number && std::holds_alternative<std::string>(value)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (type == ParamColumn::Type::Text && std::holds_alternative<double>(value)) {
    return formatShortest(std::get<double>(value));
  }
  return value;
}

toml::array toTomlArray(const Vec3mm& v) {
  return toml::array{v[0], v[1], v[2]};
}

// The value of a model parameter in a resolved model: numbers as numbers, everything else as
// the plain text of its TOML value ("" for a ligament or contact pair the model does not have).
ParamValue readModelValue(const ModelConfig& config, const std::string& key) {
  const std::optional<ModelValue> value = getModelValue(config, key);
  if (!value) return std::string();
  switch (static_cast<FieldKind>(value->index())) {
    case FieldKind::Number:
      return std::get<double>(*value);
    case FieldKind::Integer:
      return static_cast<double>(std::get<int>(*value));
    case FieldKind::Boolean:
      return std::string(std::get<bool>(*value) ? "true" : "false");
    case FieldKind::Text:
      return std::get<std::string>(*value);
    case FieldKind::Vector3:
      return formatPlainValue(toTomlArray(std::get<Vec3mm>(*value)));
    case FieldKind::Bundles: {
      toml::array bundles;
      for (const BundleParams& b : std::get<std::vector<BundleParams>>(*value)) {
        bundles.push_back(toml::table{{"origin_mm", toTomlArray(b.origin_mm)},
                                      {"insertion_mm", toTomlArray(b.insertion_mm)},
                                      {"stiffness_N", b.stiffness_N}});
      }
      return formatPlainValue(bundles);
    }
  }
  return std::string();
}

}  // namespace

void checkStudySettings(const StudySpec& spec) {
  for (const Setting& setting : listAllSettings(spec)) {
    if (!isModelKey(setting.key)) {
      throw InputError("not a model parameter (`tkasim defaults` lists them all)" +
                           formatSuggestion(setting.key, listModelKeysNear(setting.key)),
                       spec.source, setting.key_line > 0 ? setting.key_line : setting.line,
                       setting.key);
    }
    try {
      toModelValue(setting.key, *setting.value);
    } catch (const InputError& error) {
      throw InputError(error.message(), spec.source, setting.line, error.key());
    }
  }
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string describeParameter(const SampledParameter& parameter) {
  std::string targets;
  for (const SampledTarget& target : parameter.targets) {
    targets += (targets.empty() ? "" : ", ") + target.key;
  }
  const std::string how = parameter.relation == Relation::Scale    ? "factor on "
                          : parameter.relation == Relation::Offset ? "offset of "
                                                                   : "";
  return describeDistribution(parameter.distribution) + ": " + how + targets;
}

CaseColumnInfo makeColumnInfo(std::string name, std::string role, std::string unit,
                              std::string description) {
  CaseColumnInfo info;
  info.name = std::move(name);
  info.role = std::move(role);
  info.unit = std::move(unit);
  info.description = std::move(description);
  return info;
}

// The columns of /cases after the fixed ones, with their roles and units.
void makeColumns(const StudySpec& spec, const ModelConfig& base, ResolvedStudy& study) {
  for (const std::string& key : listVariedKeys(spec)) {
    study.columns.push_back({key, readModelValue(base, key).index() == 0
                                      ? ParamColumn::Type::Number
                                      : ParamColumn::Type::Text});
    const FieldInfo* info = findModelField(key);
    study.column_info.push_back(
        makeColumnInfo(key, "parameter", info ? info->unit : "", info ? info->doc : ""));
  }
  study.draw_column = study.columns.size();
  if (spec.sampling) {
    for (const SampledParameter& parameter : spec.sampling->parameters) {
      const std::string name = "sampled." + parameter.name;
      study.columns.push_back({name, ParamColumn::Type::Number});
      study.column_info.push_back(makeColumnInfo(
          name, "sampled",
          parameter.relation == Relation::Scale ? "1" : parameter.targets.front().unit,
          describeParameter(parameter)));
    }
  }
  study.output_column = study.columns.size();
  for (const OutputSpec& output : spec.outputs) {
    study.columns.push_back({output.name, ParamColumn::Type::Number});
    CaseColumnInfo info = makeColumnInfo(output.name, "output", output.unit, output.description);
    if (output.threshold) {
      info.sense = output.threshold->at_most ? "<=" : ">=";
      info.limit = output.threshold->limit;
    }
    study.column_info.push_back(std::move(info));
  }
}

// Sets the sampled values of case c (at its grid point's model) as overrides; a value that
// cannot be set is the case's rejection.
void applySample(const SamplingSpec& sampling, const UnitDesign& design,
                 const ModelConfig& grid_model, ResolvedCase& c) {
  std::map<std::string, ModelValue> fields;
  std::map<std::string, int> lines;
  for (std::size_t p = 0; p < sampling.parameters.size(); ++p) {
    const SampledParameter& parameter = sampling.parameters[p];
    const double draw =
        calcQuantile(parameter.distribution, design.at(static_cast<std::size_t>(c.spec.point), p));
    c.draws.push_back(draw);
    for (const SampledTarget& target : parameter.targets) {
      auto field = fields.find(target.field);
      if (field == fields.end()) {
        const std::optional<ModelValue> value = getModelValue(grid_model, target.field);
        if (!value) {
          throw InputError("sampled '" + target.key + "', but the model of this case has no " +
                               target.field.substr(0, target.field.rfind('.')),
                           "", parameter.line, target.key);
        }
        field = fields.emplace(target.field, *value).first;
        lines[target.field] = parameter.line;
      }
      applyDraw(target, parameter.relation, draw, field->second);
    }
  }
  for (const auto& [key, value] : fields) {
    c.spec.overrides[key] = Setting{key, NodePtr(makeValueNode(value)), lines[key]};
    c.sampled_fields.push_back(key);
  }
}

// The parts of a study its cases share (base model, columns, sampling design); no case yet.
struct PreparedStudy {
  BaseModel base;
  ResolvedStudy study;
};

PreparedStudy prepareStudy(StudySpec spec) {
  checkStudySettings(spec);
  PreparedStudy prepared;
  prepared.study.spec = std::move(spec);
  const StudySpec& s = prepared.study.spec;
  prepared.base = loadBaseModel(s);
  prepared.study.base_model_toml = prepared.base.model_toml;
  makeColumns(s, prepared.base.config, prepared.study);
  if (s.sampling) prepared.study.design = makeSamplingDesign(*s.sampling);
  return prepared;
}

// The column values of a case whose model is not known (rejected, or not resolved yet): the
// values its overrides set, else the base model's; draws and outputs NaN.
std::vector<ParamValue> makeUnresolvedParams(const BaseModel& base, const ResolvedStudy& study,
                                             const Settings& overrides) {
  std::vector<ParamValue> params;
  for (std::size_t i = 0; i < study.draw_column; ++i) {
    const ParamColumn& column = study.columns[i];
    const auto set = overrides.find(column.key);
    params.push_back(set != overrides.end()
                         ? makeParamValue(*set->second.value, column.type)
                         : conform(readModelValue(base.config, column.key), column.type));
  }
  params.resize(study.columns.size(), kNaN);
  return params;
}

// Resolves one case; grid_models caches the model of its grid point before sampling.
ResolvedCase resolveCase(const PreparedStudy& prepared, const CaseSpec& case_spec,
                         std::map<int, ResolvedModel>& grid_models) {
  const ResolvedStudy& study = prepared.study;
  const StudySpec& spec = study.spec;
  const BaseModel& base = prepared.base;
  ResolvedCase c;
  c.spec = case_spec;
  std::string rejection;
  if (c.spec.grid >= 0) {
    auto grid = grid_models.find(c.spec.grid);
    if (grid == grid_models.end()) {
      grid =
          grid_models
              .emplace(c.spec.grid, resolveModel(base, c.spec.overrides,
                                                 base.name + " with the settings of grid point " +
                                                     std::to_string(c.spec.grid)))
              .first;
    }
    if (!grid->second.config) {
      rejection = grid->second.rejection;
    } else {
      try {
        applySample(*spec.sampling, *study.design, *grid->second.config, c);
      } catch (const InputError& error) {
        rejection = InputError(error.message(), spec.source, error.line(), error.key()).what();
      }
    }
  }
  c.overrides_toml = formatOverrides(c.spec.overrides);
  ResolvedModel model =
      resolveModel(base, c.spec.overrides, base.name + " with the overrides of case " + c.spec.id);
  c.config = std::move(model.config);
  c.model_toml = std::move(model.model_toml);
  c.hash = std::move(model.hash);
  c.rejection = std::move(model.rejection);
  if (!rejection.empty()) {
    c.config.reset();
    c.model_toml.clear();
    c.rejection = rejection;
  }
  if (!c.config) {
    c.params = makeUnresolvedParams(base, study, c.spec.overrides);
  } else {
    for (std::size_t i = 0; i < study.draw_column; ++i) {
      const ParamColumn& column = study.columns[i];
      c.params.push_back(conform(readModelValue(*c.config, column.key), column.type));
    }
  }
  c.params.resize(study.draw_column, kNaN);
  for (std::size_t p = 0; p < study.output_column - study.draw_column; ++p) {
    c.params.push_back(p < c.draws.size() ? c.draws[p] : kNaN);
  }
  c.params.resize(study.columns.size(), kNaN);
  return c;
}

std::string pad(const std::string& text, std::size_t width) {
  return text + std::string(width - std::min(width, text.size()), ' ');
}

// The listing's lines before the cases.
std::string formatListingHeader(const StudySpec& spec) {
  std::ostringstream out;
  out << "study " << spec.name << " (" << spec.source << "), base model "
      << (spec.base_model.empty() ? std::string("built-in default") : spec.base_model.string())
      << "\n";
  for (const auto& [key, setting] : spec.model) {
    out << "  every case: " << key << " = " << formatTomlValue(*setting.value) << "\n";
  }
  if (spec.sampling) {
    out << "  sampling: " << describeSampling(*spec.sampling) << "\n";
    for (const SampledParameter& parameter : spec.sampling->parameters) {
      out << "    " << parameter.name << " ~ " << describeParameter(parameter) << "\n";
    }
  }
  for (const OutputSpec& output : spec.outputs) {
    out << "  output " << output.name << ": " << output.description << "\n";
  }
  return out.str();
}

std::string formatColumnTitles(std::size_t id_width, std::size_t label_width) {
  return "  " + pad("id", id_width) + "  " + pad("label", label_width) + "  overrides\n";
}

// A case's line (and its rejection's).
std::string formatCaseLine(const StudySpec& spec, const ResolvedCase& c, std::size_t id_width,
                           std::size_t label_width) {
  std::string overrides;
  for (const auto& [key, setting] : c.spec.overrides) {
    if (std::find(c.sampled_fields.begin(), c.sampled_fields.end(), key) !=
        c.sampled_fields.end()) {
      continue;  // listed as its draws
    }
    overrides += (overrides.empty() ? "" : ", ") + key + " = " + formatTomlValue(*setting.value);
  }
  for (std::size_t p = 0; p < c.draws.size(); ++p) {
    overrides += (overrides.empty() ? "" : ", ") + spec.sampling->parameters[p].name + " ~ " +
                 formatShortest(c.draws[p]);
  }
  std::string line = "  " + pad(c.spec.id, id_width) + "  " + pad(c.spec.label, label_width) +
                     "  " + (overrides.empty() ? "(none)" : overrides) + "\n";
  if (!c.rejection.empty()) {
    line += "  " + std::string(id_width, ' ') + "  input rejected: " + c.rejection + "\n";
  }
  return line;
}

std::string formatCaseCount(std::size_t count, std::size_t rejected) {
  std::string text = std::to_string(count) + (count == 1 ? " case" : " cases");
  if (rejected > 0) text += " (" + std::to_string(rejected) + " with a rejected model)";
  return text + "\n";
}

}  // namespace

ResolvedStudy resolveStudy(StudySpec spec) {
  PreparedStudy prepared = prepareStudy(std::move(spec));
  std::map<int, ResolvedModel> grid_models;
  for (const CaseSpec& case_spec : expandStudy(prepared.study.spec)) {
    prepared.study.cases.push_back(resolveCase(prepared, case_spec, grid_models));
  }
  return std::move(prepared.study);
}

ResolvedCases::ResolvedCases(const ResolvedStudy& study) : study_(study) {}

ResolvedCase ResolvedCases::peek(std::size_t index) const {
  return study_.cases.at(index);
}

ResolvedCase ResolvedCases::resolve(std::size_t index) {
  return study_.cases.at(index);
}

struct StudyStream::State {
  explicit State(StudySpec spec)
      : prepared(prepareStudy(std::move(spec))), expansion(prepared.study.spec) {
    requireRunnableCaseCount(prepared.study.spec, expansion.size());
  }
  PreparedStudy prepared;
  CaseExpansion expansion;                   // refers to prepared.study.spec
  std::map<int, ResolvedModel> grid_models;  // the model of the last grid point resolved
};

StudyStream::StudyStream(StudySpec spec) : state_(std::make_unique<State>(std::move(spec))) {}

StudyStream::~StudyStream() = default;

const ResolvedStudy& StudyStream::study() const {
  return state_->prepared.study;
}

std::size_t StudyStream::size() const {
  return state_->expansion.size();
}

ResolvedCase StudyStream::peek(std::size_t index) const {
  ResolvedCase c;
  c.spec = state_->expansion.at(index);
  c.params = makeUnresolvedParams(state_->prepared.base, state_->prepared.study, c.spec.overrides);
  return c;
}

ResolvedCase StudyStream::resolve(std::size_t index) {
  const CaseSpec spec = state_->expansion.at(index);
  std::map<int, ResolvedModel>& grid_models = state_->grid_models;
  if (!grid_models.empty() && grid_models.begin()->first != spec.grid) grid_models.clear();
  return resolveCase(state_->prepared, spec, grid_models);
}

std::string formatCaseListing(const ResolvedStudy& study) {
  std::size_t id_width = 2, label_width = 5, rejected = 0;
  for (const ResolvedCase& c : study.cases) {
    id_width = std::max(id_width, c.spec.id.size());
    label_width = std::max(label_width, c.spec.label.size());
  }
  std::string text = formatListingHeader(study.spec) + formatColumnTitles(id_width, label_width);
  for (const ResolvedCase& c : study.cases) {
    text += formatCaseLine(study.spec, c, id_width, label_width);
    if (!c.rejection.empty()) ++rejected;
  }
  return text + formatCaseCount(study.cases.size(), rejected);
}

CaseListing listStudyCases(StudySpec spec) {
  const PreparedStudy prepared = prepareStudy(std::move(spec));
  const StudySpec& s = prepared.study.spec;
  const CaseExpansion expansion(s);
  CaseListing listing;
  listing.count = expansion.size();
  const bool all = listing.count <= kListAllCasesUpTo;
  const std::size_t head = all ? listing.count : kListedCasesAtEachEnd;
  const std::size_t tail_start = all ? listing.count : listing.count - kListedCasesAtEachEnd;
  std::vector<ResolvedCase> listed;
  std::map<int, ResolvedModel> grid_models;
  // Every case of a study that can run is made (its label checked, ~3 us a case); of a larger
  // one only the listed cases (the caller refuses it).
  const bool make_all = listing.count <= kMaxStudyCases;
  for (std::size_t i = 0; i < listing.count; i = (make_all || i + 1 != head) ? i + 1 : tail_start) {
    CaseSpec c = expansion.at(i);
    if (i < head || i >= tail_start) listed.push_back(resolveCase(prepared, c, grid_models));
  }
  std::size_t id_width = 2, label_width = 5;
  for (const ResolvedCase& c : listed) {
    id_width = std::max(id_width, c.spec.id.size());
    label_width = std::max(label_width, c.spec.label.size());
  }
  listing.text = formatListingHeader(s) + formatColumnTitles(id_width, label_width);
  for (std::size_t k = 0; k < listed.size(); ++k) {
    if (!all && k == head) {
      listing.text += "  ... " + std::to_string(listing.count - 2 * kListedCasesAtEachEnd) +
                      " cases not listed (their models are resolved and checked when they run)\n";
    }
    listing.text += formatCaseLine(s, listed[k], id_width, label_width);
    if (!listed[k].rejection.empty()) ++listing.rejected;
  }
  listing.text += formatCaseCount(listing.count, listing.rejected);
  return listing;
}

StudySpec makeSingleModelStudy(const std::string& model_path) {
  StudySpec spec;
  if (model_path.empty()) {
    spec.source = "<built-in default model>";
    spec.name = "default";
    return spec;
  }
  spec.source = model_path;
  spec.text = readInputFile(model_path, "model file");
  spec.name = std::filesystem::path(model_path).stem().string();
  spec.base_model = model_path;
  return spec;
}

}  // namespace tkasim::study
