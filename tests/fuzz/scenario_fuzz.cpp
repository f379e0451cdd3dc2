// Fuzz target: the scenario loader (scenario/src/loader.cpp) on any text.
// Properties: bad input is answered by a std::exception (the load error naming file, key and
// value), never by a crash, a sanitizer report or another exception type; a scenario that loads
// is written by to_yaml (the run folder's scenario.yaml) and loads back equal.
#include "fuzz_check.hpp"
#include "swarmnav/scenario/scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sc = swarmnav::scenario;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sc::Scenario s;
  try {
    s = sc::load_scenario_text(text, "fuzz.yaml");
  } catch (const std::exception&) {
    return 0;  // rejected with a message: the expected answer to most inputs
  }
  sc::Scenario back;
  bool reloaded = true;
  try {
    back = sc::load_scenario_text(sc::to_yaml(s), "fuzz-roundtrip.yaml");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "to_yaml output does not load: %s\n", e.what());
    reloaded = false;
  }
  SWARMNAV_FUZZ_CHECK(reloaded, "a loaded scenario's to_yaml loads again");
  SWARMNAV_FUZZ_CHECK(back == s, "to_yaml -> load gives the same scenario");
  return 0;
}
