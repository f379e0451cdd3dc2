// Temporary stub: the loader is being written (engineer "scenario").
#include "swarmnav/scenario/scenario.hpp"

namespace swarmnav::scenario {
namespace {
[[noreturn]] void not_implemented(const char* what) {
  throw std::logic_error(std::string("swarmnav::scenario::") + what + ": not implemented yet");
}
}  // namespace
Scenario load_scenario_file(const std::string&) { not_implemented("load_scenario_file"); }
Scenario load_scenario_text(const std::string&, const std::string&) { not_implemented("load_scenario_text"); }
Scenario default_outdoor_scenario(int) { not_implemented("default_outdoor_scenario"); }
Scenario default_indoor_corridor(const std::string&, double, int, std::uint64_t) {
  not_implemented("default_indoor_corridor");
}
std::string to_yaml(const Scenario&) { not_implemented("to_yaml"); }
void validate(const Scenario&) { not_implemented("validate"); }
bool operator==(const Scenario&, const Scenario&) { not_implemented("operator=="); }
}  // namespace swarmnav::scenario
