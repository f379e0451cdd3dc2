#pragma once
// Loads a scenario text that must be refused and returns the ScenarioError (the test fails when the
// text loads), for the tests of scenario errors and limits.
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarmnav::testing {

inline scenario::ScenarioError load_error(const std::string& yaml, const std::string& file) {
  try {
    scenario::load_scenario_text(yaml, file);
  } catch (const scenario::ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return scenario::ScenarioError("", 0, "", "", "");
}

}  // namespace swarmnav::testing
