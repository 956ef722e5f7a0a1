// A run's output channel by name, for the simulation tests (tests/engine/quasi_static_test.cpp,
// knee_simulation_test.cpp): its values, or a std::runtime_error naming the missing channel (a
// test that asks for a channel a run lacks fails with that name instead of crashing).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/sim/run_result.hpp"

namespace tkasim::test {

inline const std::vector<double>& series(const RunResult& run, const std::string& name) {
  const Channel* c = run.findChannel(name);
  if (!c) throw std::runtime_error("no channel " + name);
  return c->values;
}

}  // namespace tkasim::test
