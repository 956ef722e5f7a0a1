#include "study/store/case_record.hpp"

#include <array>
#include <utility>

#include "engine/common/input_error.hpp"

namespace tkasim::study {
namespace {

constexpr std::array<std::pair<CaseStatus, std::string_view>, 9> kStatusNames = {{
    {CaseStatus::Pending, "pending"},
    {CaseStatus::Completed, "completed"},
    {CaseStatus::NotANumber, "not_a_number"},
    {CaseStatus::Diverged, "diverged"},
    {CaseStatus::FemurOffInsert, "femur_off_insert"},
    {CaseStatus::ControllerSaturated, "controller_saturated"},
    {CaseStatus::WallTimeLimit, "wall_time_limit"},
    {CaseStatus::InputRejected, "input_rejected"},
    {CaseStatus::Failed, "failed"},
}};

}  // namespace

std::string_view toString(CaseStatus status) {
  for (const auto& [value, name] : kStatusNames) {
    if (value == status) return name;
  }
  TKASIM_DEMAND(false);
  return {};
}

CaseStatus parseCaseStatus(std::string_view name) {
  for (const auto& [value, known] : kStatusNames) {
    if (known == name) return value;
  }
  throw InputError("unknown case status '" + std::string(name) + "'");
}

CaseStatus toCaseStatus(RunStatus status) {
  switch (status) {
    case RunStatus::Completed:
      return CaseStatus::Completed;
    case RunStatus::NotANumber:
      return CaseStatus::NotANumber;
    case RunStatus::Diverged:
      return CaseStatus::Diverged;
    case RunStatus::FemurOffInsert:
      return CaseStatus::FemurOffInsert;
    case RunStatus::ControllerSaturated:
      return CaseStatus::ControllerSaturated;
    case RunStatus::WallTimeLimit:
      return CaseStatus::WallTimeLimit;
    case RunStatus::InputRejected:
      return CaseStatus::InputRejected;
  }
  TKASIM_DEMAND(false);
  return CaseStatus::Failed;
}

std::optional<RunStatus> toRunStatus(CaseStatus status) {
  switch (status) {
    case CaseStatus::Completed:
      return RunStatus::Completed;
    case CaseStatus::NotANumber:
      return RunStatus::NotANumber;
    case CaseStatus::Diverged:
      return RunStatus::Diverged;
    case CaseStatus::FemurOffInsert:
      return RunStatus::FemurOffInsert;
    case CaseStatus::ControllerSaturated:
      return RunStatus::ControllerSaturated;
    case CaseStatus::WallTimeLimit:
      return RunStatus::WallTimeLimit;
    case CaseStatus::InputRejected:
      return RunStatus::InputRejected;
    case CaseStatus::Pending:
    case CaseStatus::Failed:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace tkasim::study
