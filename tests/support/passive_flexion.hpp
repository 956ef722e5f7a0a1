// The default design in a passive flexion (engine/MODEL.md 7b) from 0 deg to end_flexion_deg in
// duration_s, started seated (the passive flexion's start), for the simulation tests
// (tests/engine/knee_simulation_test.cpp, quasi_static_test.cpp).
#pragma once

#include "engine/model/model_config.hpp"

namespace tkasim::test {

inline ModelConfig passiveFlexion(double end_flexion_deg, double duration_s) {
  ModelConfig c = defaultModelConfig();
  c.activity.kind = "passive_flexion";
  c.activity.start_pose = "seated";
  c.activity.start_flexion_deg = 0;
  c.activity.end_flexion_deg = end_flexion_deg;
  c.activity.duration_s = duration_s;
  return c;
}

}  // namespace tkasim::test
