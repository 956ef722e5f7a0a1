// A study with every case's model resolved (model_resolution.hpp): the base model (a file, or
// the built-in default) with the study's [model] settings and the case's overrides set by key
// path, checked by the engine, printed canonically and hashed (the case hash is described
// there).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/model_config.hpp"
#include "study/store/case_columns.hpp"
#include "study/store/case_record.hpp"
#include "study/sweep/case_expansion.hpp"
#include "study/sweep/model_resolution.hpp"

namespace tkasim::study {

struct ResolvedCase {
  CaseSpec spec;                      // a sampled case's overrides include its sampled values
  std::optional<ModelConfig> config;  // none when the engine rejected the case's model
  std::string model_toml;             // canonical model text ("" when rejected)
  std::string hash;
  std::string rejection;  // why the model was rejected (InputError text)
  // The case's value of each column (ResolvedStudy::columns): varied keys, draws (NaN outside
  // the sample), outputs (NaN until the case has run).
  std::vector<ParamValue> params;
  std::string overrides_toml;  // the case's overrides as TOML
  std::vector<double> draws;   // a sampled case: d of each sampled parameter; else empty
  std::vector<std::string> sampled_fields;  // the overrides that hold sampled values
};

struct ResolvedStudy {
  StudySpec spec;
  std::string base_model_toml;  // canonical text of the base model with [model]
  // The /cases columns after the fixed ones: the varied keys, then one draw per sampled
  // parameter ("sampled.<name>"), then one per output; with their roles and units.
  std::vector<ParamColumn> columns;
  std::vector<CaseColumnInfo> column_info;
  std::size_t draw_column = 0;       // index of the first draw column
  std::size_t output_column = 0;     // index of the first output column
  std::optional<UnitDesign> design;  // the sampling design ([sampling])
  std::vector<ResolvedCase> cases;   // in expansion order
};

// Checks every key path and value of the study against the model (isModelKey, toModelValue);
// throws InputError naming the study file, line and key (an unknown key at the line of its
// name, with the closest model keys).
void checkStudySettings(const StudySpec& spec);

// Checks the study, loads the base model, expands and resolves every case. Throws InputError
// for an error of the study file or of the base model (with its [model] settings); a case whose
// own overrides make the model invalid is returned with its rejection instead, so that it is
// recorded as input_rejected and the others run.
// A sampled case's values: its grid point's model (the base model with the grid point's
// overrides) gives the base value of every target; draw d = F^-1(u) of each parameter at the
// case's design point sets its targets (sampled_target.hpp), and the changed fields become
// overrides of the case (a number, a vector, a ligament's bundles), set after the grid point's,
// so that the hash covers them. The same seed gives the same values and hashes.
ResolvedStudy resolveStudy(StudySpec spec);

// The cases of a study in expansion order, as a runner takes them (study_runner.hpp): each
// case as far as it is known without resolving its model, and each case resolved on request.
class CaseSource {
 public:
  virtual ~CaseSource() = default;
  // The parts of the study its cases share (spec, base model text, columns, design); `cases`
  // is empty for a StudyStream.
  virtual const ResolvedStudy& study() const = 0;
  virtual std::size_t size() const = 0;
  // Case `index` before its model is resolved: its spec and column values (the values its
  // overrides set, else the base model's; draws and outputs NaN), no model and no hash. A study
  // resolved whole gives the resolved case.
  virtual ResolvedCase peek(std::size_t index) const = 0;
  // Case `index` resolved: resolveStudy's cases[index].
  virtual ResolvedCase resolve(std::size_t index) = 0;
};

// A study resolved whole (resolveStudy) as a CaseSource; refers to the study, which must
// outlive it.
class ResolvedCases final : public CaseSource {
 public:
  explicit ResolvedCases(const ResolvedStudy& study);
  const ResolvedStudy& study() const override { return study_; }
  std::size_t size() const override { return study_.cases.size(); }
  ResolvedCase peek(std::size_t index) const override;
  ResolvedCase resolve(std::size_t index) override;

 private:
  const ResolvedStudy& study_;
};

// A study whose cases are made and resolved one at a time on request (`tkasim study`): it holds
// the study's shared parts and no case, so that a runner of a study of 10^6 cases holds only the
// cases it has resolved and not yet dropped. A case resolves to resolveStudy's cases[index] in
// any order; resolved in increasing order, a sampled study's grid point model is made once.
class StudyStream final : public CaseSource {
 public:
  // Checks the study and loads its base model as resolveStudy does, and refuses a study of more
  // than kMaxStudyCases cases (InputError); resolves no case.
  explicit StudyStream(StudySpec spec);
  StudyStream(const StudyStream&) = delete;
  StudyStream& operator=(const StudyStream&) = delete;
  ~StudyStream() override;

  const ResolvedStudy& study() const override;
  std::size_t size() const override;
  ResolvedCase peek(std::size_t index) const override;
  ResolvedCase resolve(std::size_t index) override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The study of a single model file (`tkasim run`): one case c0000, no overrides. An empty path
// means the built-in default model (name "default").
StudySpec makeSingleModelStudy(const std::string& model_path);

// The listing of a resolved study: every case with its id, label and overrides (and why its
// model is rejected, if it is), then the count.
std::string formatCaseListing(const ResolvedStudy& study);

// `tkasim study --dry-run` lists every case of a study of at most kListAllCasesUpTo cases, and
// of a larger one the first and last kListedCasesAtEachEnd (resolving a model costs ~1.5 ms).
constexpr std::size_t kListAllCasesUpTo = 1000;
constexpr std::size_t kListedCasesAtEachEnd = 10;

struct CaseListing {
  std::string text;          // as formatCaseListing, with a line for the cases left out
  std::size_t count = 0;     // cases of the study
  std::size_t rejected = 0;  // listed cases whose model the engine rejects
};

// The dry run's listing without holding the study's cases: every case is made one at a time
// (CaseExpansion: labels checked; of a study above kMaxStudyCases only the listed ones), only
// the listed ones are resolved. Throws InputError as
// resolveStudy does for the study file and the base model; it does not refuse a study of more
// than kMaxStudyCases cases (the caller says that it cannot run).
CaseListing listStudyCases(StudySpec spec);

}  // namespace tkasim::study
