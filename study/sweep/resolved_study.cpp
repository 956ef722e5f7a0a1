#include "study/sweep/resolved_study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "engine/common/input_error.hpp"
#include "engine/model/model_registry.hpp"
#include "study/sha256.hpp"

namespace tkasim::study {
namespace {

// The base model file's table (empty for the built-in default).
toml::table loadBaseTable(const StudySpec& spec) {
  if (spec.base_model.empty()) return {};
  const std::string path = spec.base_model.string();
  std::ifstream in(spec.base_model, std::ios::binary);
  if (!in) {
    throw InputError("cannot read the base model file '" + path + "'", spec.source,
                     spec.base_model_line, "base_model");
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return toml::parse(text.str(), path);
  } catch (const toml::parse_error& error) {
    throw InputError("TOML syntax error: " + std::string(error.description()), path,
                     static_cast<int>(error.source().begin.line));
  }
}

std::string baseModelName(const StudySpec& spec) {
  return spec.base_model.empty() ? std::string("<built-in default model>")
                                 : spec.base_model.string();
}

void applySettings(toml::table& table, const Settings& settings, const std::string& source) {
  for (const auto& [key, setting] : settings) {
    try {
      setByKeyPath(table, key, *setting.value);
    } catch (const InputError& error) {
      throw InputError(error.message(), source, setting.line, key);
    }
  }
}

std::string formatOverrides(const Settings& overrides) {
  toml::table table;
  for (const auto& [key, setting] : overrides) setByKeyPath(table, key, *setting.value);
  std::ostringstream out;
  out << toml::toml_formatter(table, toml::format_flags::none);
  return out.str();
}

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
// the plain text of its TOML value.
ParamValue readModelValue(ModelConfig config, const std::string& key) {
  for (const Field& field : listFields(config)) {
    if (field.key != key) continue;
    switch (field.kind) {
      case FieldKind::Number:
        return *static_cast<const double*>(field.target);
      case FieldKind::Integer:
        return static_cast<double>(*static_cast<const int*>(field.target));
      case FieldKind::Boolean:
        return std::string(*static_cast<const bool*>(field.target) ? "true" : "false");
      case FieldKind::Text:
        return *static_cast<const std::string*>(field.target);
      case FieldKind::Vector3:
        return formatPlainValue(toTomlArray(*static_cast<const Vec3mm*>(field.target)));
      case FieldKind::Bundles: {
        toml::array bundles;
        for (const BundleParams& b : *static_cast<const std::vector<BundleParams>*>(field.target)) {
          bundles.push_back(toml::table{{"origin_mm", toTomlArray(b.origin_mm)},
                                        {"insertion_mm", toTomlArray(b.insertion_mm)},
                                        {"stiffness_N", b.stiffness_N}});
        }
        return formatPlainValue(bundles);
      }
    }
  }
  return std::string();  // a key of a ligament or contact pair this model does not have
}

}  // namespace

std::string calcCaseHash(const std::string& model_toml) {
  Sha256 sha;
  sha.update(model_toml);
  sha.update("\nengine_version = \"" TKASIM_VERSION "\"\n");
  return toHex(sha.finish());
}

void checkStudySettings(const StudySpec& spec) {
  for (const Setting& setting : listAllSettings(spec)) {
    if (!isModelKey(setting.key)) {
      throw InputError("not a model parameter (`tkasim defaults` lists them all)", spec.source,
                       setting.line, setting.key);
    }
    try {
      checkModelValue(setting.key, *setting.value);
    } catch (const InputError& error) {
      throw InputError(error.message(), spec.source, setting.line, setting.key);
    }
  }
}

toml::table makeBaseModelTable(const StudySpec& spec) {
  toml::table base = loadBaseTable(spec);
  applySettings(base, spec.model, spec.source);
  return base;
}

ResolvedStudy resolveStudy(StudySpec spec) {
  checkStudySettings(spec);
  ResolvedStudy study;
  const toml::table base = makeBaseModelTable(spec);
  const std::string base_name = baseModelName(spec);
  const ModelConfig base_config = parseModelTable(base, base_name);
  study.base_model_toml = formatModelToml(base_config, false);

  const std::vector<CaseSpec> cases = expandStudy(spec);
  for (const std::string& key : listVariedKeys(spec)) {
    study.columns.push_back({key, readModelValue(base_config, key).index() == 0
                                      ? ParamColumn::Type::Number
                                      : ParamColumn::Type::Text});
  }
  for (const CaseSpec& case_spec : cases) {
    ResolvedCase c;
    c.spec = case_spec;
    c.overrides_toml = formatOverrides(c.spec.overrides);
    toml::table table = base;
    try {
      applySettings(table, c.spec.overrides, spec.source);
      c.config = parseModelTable(
          table, c.spec.overrides.empty() ? base_name
                                          : base_name + " with the overrides of case " + c.spec.id);
      c.model_toml = formatModelToml(*c.config, false);
      c.hash = calcCaseHash(c.model_toml);
    } catch (const InputError& error) {
      c.config.reset();
      c.rejection = error.what();
      std::ostringstream text;
      text << toml::toml_formatter(table, toml::format_flags::none);
      c.hash = calcCaseHash(text.str());
    }
    for (const ParamColumn& column : study.columns) {
      const auto set = c.spec.overrides.find(column.key);
      if (c.config) {
        c.params.push_back(conform(readModelValue(*c.config, column.key), column.type));
      } else if (set != c.spec.overrides.end()) {
        c.params.push_back(makeParamValue(*set->second.value, column.type));
      } else {
        c.params.push_back(conform(readModelValue(base_config, column.key), column.type));
      }
    }
    study.cases.push_back(std::move(c));
  }
  study.spec = std::move(spec);
  return study;
}

std::string formatCaseListing(const ResolvedStudy& study) {
  std::size_t id_width = 2, label_width = 5;
  for (const ResolvedCase& c : study.cases) {
    id_width = std::max(id_width, c.spec.id.size());
    label_width = std::max(label_width, c.spec.label.size());
  }
  std::ostringstream out;
  out << "study " << study.spec.name << " (" << study.spec.source << "), base model "
      << (study.spec.base_model.empty() ? std::string("built-in default")
                                        : study.spec.base_model.string())
      << "\n";
  for (const auto& [key, setting] : study.spec.model) {
    out << "  every case: " << key << " = " << formatTomlValue(*setting.value) << "\n";
  }
  const auto pad = [](const std::string& text, std::size_t width) {
    return text + std::string(width - std::min(width, text.size()), ' ');
  };
  out << "  " << pad("id", id_width) << "  " << pad("label", label_width) << "  overrides\n";
  std::size_t rejected = 0;
  for (const ResolvedCase& c : study.cases) {
    std::string overrides;
    for (const auto& [key, setting] : c.spec.overrides) {
      overrides += (overrides.empty() ? "" : ", ") + key + " = " + formatTomlValue(*setting.value);
    }
    out << "  " << pad(c.spec.id, id_width) << "  " << pad(c.spec.label, label_width) << "  "
        << (overrides.empty() ? "(none)" : overrides) << "\n";
    if (!c.rejection.empty()) {
      ++rejected;
      out << "  " << std::string(id_width, ' ') << "  input rejected: " << c.rejection << "\n";
    }
  }
  out << study.cases.size() << (study.cases.size() == 1 ? " case" : " cases");
  if (rejected > 0) out << " (" << rejected << " with a rejected model)";
  out << "\n";
  return out.str();
}

StudySpec makeSingleModelStudy(const std::string& model_path) {
  StudySpec spec;
  if (model_path.empty()) {
    spec.source = "<built-in default model>";
    spec.name = "default";
    return spec;
  }
  std::ifstream in(model_path, std::ios::binary);
  if (!in) throw InputError("cannot read the model file", model_path);
  std::ostringstream text;
  text << in.rdbuf();
  spec.source = model_path;
  spec.text = text.str();
  spec.name = std::filesystem::path(model_path).stem().string();
  spec.base_model = model_path;
  return spec;
}

}  // namespace tkasim::study
