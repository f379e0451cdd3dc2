#include "swarmnav/agent/swarm_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {

SwarmMap::SwarmMap(double T_msg) : T_msg_(T_msg) {
  if (!(T_msg > 0.0) || !std::isfinite(T_msg))
    throw std::invalid_argument("SwarmMap: T_msg must be finite and > 0 (got " + std::to_string(T_msg) + ")");
}

bool SwarmMap::update(const transport::SwarmEntry& e) {
  if (!std::isfinite(e.stamp) || !e.r_o.allFinite() || !e.v_o.allFinite() || !e.u_o.allFinite()) return false;
  auto it = entries_.find(e.agent_id);
  if (it == entries_.end()) {
    entries_.emplace(e.agent_id, e);
    return true;
  }
  const auto& old = it->second;
  if (e.seq < old.seq || (e.seq == old.seq && e.stamp < old.stamp)) return false;  // stale
  it->second = e;
  return false;
}

std::size_t SwarmMap::expire(double t) {
  std::size_t removed = 0;
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (t - it->second.stamp > T_msg_) {  // not updated for more than T_msg (4.3.1)
      it = entries_.erase(it);
      ++removed;
    } else {
      ++it;
    }
  }
  return removed;
}

const transport::SwarmEntry* SwarmMap::find(transport::AgentId id) const {
  auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : &it->second;
}

}  // namespace swarmnav::agent
