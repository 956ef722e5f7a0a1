// The objective of an optimisation evaluated on one run: each term's value E, each
// constraint's quantity and violation, J, and feasibility (the equations are in
// optimization_spec.hpp).
#pragma once

#include <string>
#include <vector>

#include "engine/sim/run_result.hpp"
#include "study/optimize/optimization_spec.hpp"

namespace tkasim::study {

struct ObjectiveValue {
  double objective = 0;             // J, what the algorithm is given (always finite)
  std::vector<double> terms;        // E of each target, then of each scalar term; NaN if failed
  std::vector<double> constraints;  // each constraint's quantity; NaN if failed
  std::vector<double> violations;   // v_c (failure: the failure penalty, i.e. violated)
  bool feasible = false;            // completed, terms computed, every v_c <= tolerance
  std::string problem;              // why the terms could not be taken (empty otherwise)
  bool missing_channel = false;     // the problem is a channel the run does not have
};

// J of a completed run. A term that cannot be measured (MeasureError) makes the evaluation a
// failure (J = failure_penalty, problem says why).
ObjectiveValue calcObjective(const OptimizationSpec& spec, const RunResult& run);
// The value of an evaluation whose run failed: J = failure_penalty, NaN terms and constraints.
ObjectiveValue makeFailedObjective(const OptimizationSpec& spec, std::string problem);

// Names of the terms (targets, then scalar terms), as in /evaluations `term.<name>`.
std::vector<std::string> listTermNames(const OptimizationSpec& spec);
// One line with the unit, e.g. "RMS of lateral_ap - target band, mm".
std::string describeTarget(const ProfileTarget& target);
std::string describeTerm(const ScalarTerm& term);
std::string describeConstraint(const ConstraintSpec& constraint);
std::string describeQuantity(const Quantity& quantity);

}  // namespace tkasim::study
