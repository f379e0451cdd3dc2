// Scenario: basic types. The YAML loader lives in loader.cpp.
#include "swarmnav/scenario/scenario.hpp"

#include <algorithm>
#include <utility>

namespace swarmnav::scenario {

const char* to_string(Mode m) { return m == Mode::Outdoor ? "outdoor" : "indoor"; }
const char* to_string(ClockMode c) { return c == ClockMode::Lockstep ? "lockstep" : "realtime"; }
const char* to_string(FailurePolicy p) { return p == FailurePolicy::Hover ? "hover" : "land"; }
const char* to_string(sim::Vehicle v) { return v == sim::Vehicle::Point ? "point" : "quadrotor"; }
const char* to_string(sim::QuadrotorParams::References r) {
  return r == sim::QuadrotorParams::References::Exact ? "exact" : "small_angle";
}
const char* to_string(Topology t) { return t == Topology::P2p ? "p2p" : "relay"; }

std::vector<core::AgentId> Scenario::ids() const {
  std::vector<core::AgentId> out;
  out.reserve(agents.size());
  for (const auto& a : agents) out.push_back(a.id);
  return out;
}

const AgentSpec* Scenario::find_agent(core::AgentId id) const {
  auto it = std::find_if(agents.begin(), agents.end(), [id](const AgentSpec& a) { return a.id == id; });
  return it == agents.end() ? nullptr : &*it;
}

namespace {
std::string format_error(const std::string& file, int line, const std::string& key, const std::string& what,
                         const std::string& value) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!key.empty()) msg += "key '" + key + "': ";
  msg += what;
  if (!value.empty()) msg += " (got " + value + ")";
  return msg;
}
}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string what, std::string value)
    : std::runtime_error(format_error(file, line, key, what, value)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      what_(std::move(what)),
      value_(std::move(value)) {}

}  // namespace swarmnav::scenario
