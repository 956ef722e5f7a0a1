// Expansion of a study into its cases, in this order:
//  1. the baseline (id "baseline"), when the study names one;
//  2. the product cases: the cartesian product of the axes, the first axis varying slowest (a
//     zipped axis contributes its values in step), each with the [[override]] entries whose
//     `where` matches its swept values;
//  3. the extra [[case]] entries, in file order.
// Product and extra cases get ids c0000, c0001, ... in that order. A study with no axis, no
// baseline and no extra case has a single case c0000: the base model with [model].
#pragma once

#include <string>
#include <vector>

#include "study/sweep/study_spec.hpp"

namespace tkasim::study {

struct CaseSpec {
  int index = 0;  // position in the expansion
  std::string id;
  std::string label;
  Settings overrides;  // on top of the base model and the study's [model] settings
};

// Throws InputError (study file, line, key) for a label that cannot be formatted or a study of
// more than a million cases.
std::vector<CaseSpec> expandStudy(const StudySpec& spec);

// Key paths that differ between cases (the swept keys, then those of the baseline, extra cases
// and overrides), each once: the parameter columns of /cases.
std::vector<std::string> listVariedKeys(const StudySpec& spec);

}  // namespace tkasim::study
