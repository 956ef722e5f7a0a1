// Every study shipped in studies/ reads, resolves against the current model and has the case
// count its description promises (issue 4), with no case rejected.
#include <set>

#include <gtest/gtest.h>

#include "study/sweep/resolved_study.hpp"

namespace tkasim::study {
namespace {

TEST(ShippedStudiesTest, EveryStudyResolvesWithItsCaseCount) {
  // Name, cases, distinct models. A grid's cases are distinct models; in a Saltelli design a
  // case A_B^(i) is the same model as its A case wherever the two Sobol' points share the i-th
  // coordinate (at 64 points of 16 dimensions, 33 of sensitivity_sobol's 640 cases), and the
  // estimators need those cases in their places.
  struct Shipped {
    std::string name;
    std::size_t cases, distinct;
  };
  const std::vector<Shipped> studies = {
      {"mb_pivot_offset", 10, 10},
      {"sensitivity_matrix", 24, 24},
      {"as_rise", 9, 9},
      {"conformity", 3, 3},
      {"posterior_tilt", 2, 2},
      {"trochlear_groove", 4, 4},
      {"demo", 5, 5},
      {"dm_cloud_density", 3, 3},
      {"dm_passive_flexion", 2, 2},
      {"dm_passive_flexion_fibres", 2, 2},
      {"design_responses", 6, 6},
      {"sensitivity_sobol", 640, 607},
      {"patients", 400, 400},
  };
  const std::filesystem::path folder = std::filesystem::path(TKASIM_SOURCE_DIR) / "studies";
  // Optimisation files live in studies/ too; tests/optimize/ checks them.
  const std::set<std::string> optimizations = {"screw_home", "screw_home_flexion"};
  std::size_t listed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    listed += entry.path().extension() == ".toml" &&
                      optimizations.count(entry.path().stem().string()) == 0
                  ? 1
                  : 0;
  }
  EXPECT_EQ(listed, studies.size()) << "a study in studies/ is missing from this test";
  for (const auto& [name, count, distinct] : studies) {
    SCOPED_TRACE(name);
    const ResolvedStudy study = resolveStudy(readStudyFile(folder / (name + ".toml")));
    EXPECT_EQ(study.spec.name, name);
    EXPECT_EQ(study.cases.size(), count);
    std::set<std::string> hashes;
    for (const ResolvedCase& c : study.cases) {
      EXPECT_TRUE(c.rejection.empty()) << c.spec.id << ": " << c.rejection;
      hashes.insert(c.hash);
    }
    EXPECT_EQ(hashes.size(), distinct) << "cases of the study that are the same model";
  }
}

}  // namespace
}  // namespace tkasim::study
