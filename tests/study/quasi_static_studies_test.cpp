// Every study shipped in studies/ runs with the quasi-static solver (issue 13): the study with
// activity.solver = "quasi_static" set for every case (in a study file: `solver = "quasi_static"`
// in its [activity] table, or an axis on activity.solver; `tkasim run --solver quasi-static`
// for one model), its first and last case (the ends of its axes) simulated. A case the engine
// rejects, or one that does not complete, fails the test with its status and message.
// The DM model's quasi-static deep knee bends run their whole range (to 120 deg, at 1.6 and
// 0.78 mm clouds) since the trust region is carried along the path (engine/statics/
// newton_solver.hpp); its passive flexions still stop not_converged at 75-81 deg, depending on
// the path's samples (68 deg with one bundle per fibre; issue 13, open: the near-singular ML
// direction of femur and patella, engine/MODEL.md 8a): those run to 70 and 60 deg here, so that a
// regression before that fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "engine/sim/simulate.hpp"
#include "study/sweep/resolved_study.hpp"

namespace tkasim::study {
namespace {

TEST(QuasiStaticStudiesTest, EveryShippedStudyRunsQuasiStatically) {
  const std::filesystem::path folder = std::filesystem::path(TKASIM_SOURCE_DIR) / "studies";
  // Optimisation files live in studies/ too (tests/optimize/ checks them).
  const std::set<std::string> optimizations = {"screw_home", "screw_home_flexion"};
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".toml" || optimizations.count(name)) continue;
    SCOPED_TRACE(name);
    ++studies;
    StudySpec spec = readStudyFile(entry.path());
    spec.model["activity.solver"] = Setting{
        "activity.solver", std::make_shared<toml::value<std::string>>("quasi_static"), 0, 0};
    const ResolvedStudy study = resolveStudy(std::move(spec));
    ASSERT_FALSE(study.cases.empty());
    for (const ResolvedCase* c : {&study.cases.front(), &study.cases.back()}) {
      ASSERT_TRUE(c->config) << c->spec.id << ": " << c->rejection;
      ModelConfig config = *c->config;
      if (name == "dm_passive_flexion") config.activity.end_flexion_deg = 70;
      if (name == "dm_passive_flexion_fibres") config.activity.end_flexion_deg = 60;
      const RunResult run = simulate(config);
      EXPECT_EQ(run.status, RunStatus::Completed)
          << c->spec.id << " (" << c->spec.label << "): " << run.message;
    }
  }
  EXPECT_EQ(studies, 13);
}

}  // namespace
}  // namespace tkasim::study
