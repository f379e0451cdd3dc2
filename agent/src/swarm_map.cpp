#include "swarmnav/agent/swarm_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {

SwarmMap::SwarmMap(double T_msg) : T_msg_(T_msg) {
  if (!(T_msg > 0.0) || !std::isfinite(T_msg))
    throw std::invalid_argument("SwarmMap: T_msg must be finite and > 0 (got " + std::to_string(T_msg) + ")");
}

namespace {
template <class V>
auto by_id(V& v, core::AgentId id) {
  return std::lower_bound(v.begin(), v.end(), id, [](const auto& p, core::AgentId x) { return p.first < x; });
}
}  // namespace

bool SwarmMap::update(const core::SwarmEntry& e) {
  if (!std::isfinite(e.stamp) || !e.r_o.allFinite() || !e.v_o.allFinite() || !e.u_o.allFinite()) return false;
  auto it = by_id(entries_, e.agent_id);
  if (it == entries_.end() || it->first != e.agent_id) {
    entries_.insert(it, {e.agent_id, e});
    return true;
  }
  auto& old = it->second;
  if (e.seq < old.seq || (e.seq == old.seq && e.stamp < old.stamp)) return false;  // stale
  old = e;
  return false;
}

std::size_t SwarmMap::expire(double t, std::vector<core::SwarmEntry>* expired) {
  const std::size_t before = entries_.size();
  if (expired)
    for (const auto& p : entries_)
      if (t - p.second.stamp > T_msg_) expired->push_back(p.second);
  // Not updated for more than T_msg (4.3.1).
  entries_.erase(
      std::remove_if(entries_.begin(), entries_.end(), [&](const auto& p) { return t - p.second.stamp > T_msg_; }),
      entries_.end());
  return before - entries_.size();
}

const core::SwarmEntry* SwarmMap::find(core::AgentId id) const {
  auto it = by_id(entries_, id);
  return it == entries_.end() || it->first != id ? nullptr : &it->second;
}

}  // namespace swarmnav::agent
