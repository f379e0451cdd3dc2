#pragma once
// Synthetic inputs of the outdoor agent for the agent tests (tests/agent/outdoor_*_test.cpp): a
// swarm-map entry and an own state of period k at Ts = 0.1 s (Table 4.3). No bus, no channel.
#include "swarmnav/core/messages.hpp"

#include <cstdint>

namespace swarmnav::testing {

constexpr double kInputTs = 0.1;          // s, Table 4.3
constexpr std::uint32_t kInputSwarm = 1;  // swarm id of every entry

/// The entry agent `id` makes at period k (stamp k Ts, seq k) in state s at r; wp: its waypoint index.
inline core::SwarmEntry entry(core::AgentId id, core::TaskState s, const core::Vec3& r, std::uint64_t k,
                              std::int32_t wp = -1) {
  core::SwarmEntry e;
  e.agent_id = id;
  e.swarm_id = kInputSwarm;
  e.seq = k;
  e.stamp = double(k) * kInputTs;
  e.state = s;
  e.r_o = r;
  e.waypoint = wp;
  return e;
}

/// The own state of agent `id` at period k, at r, velocity v.
inline core::AgentState own(core::AgentId id, const core::Vec3& r, std::uint64_t k,
                            const core::Vec3& v = core::Vec3::Zero()) {
  core::AgentState s;
  s.id = id;
  s.tick = k;
  s.t = double(k) * kInputTs;
  s.r_o = r;
  s.v_o = v;
  return s;
}

}  // namespace swarmnav::testing
