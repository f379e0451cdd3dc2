#pragma once
// The local view of the swarm of thesis 4.3.1 (swarmMap): one entry per agent id, replaced by newer
// entries, removed when not updated for more than T_msg.
//
// The thesis uses an unordered map; this one is a vector sorted by agent id so that every iteration
// over it (barycentres, assignment rows, collision sums) has the same order on every run and every
// bus (and stays cache-friendly for hundreds of agents).
#include "swarmnav/core/messages.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace swarmnav::agent {

class SwarmMap {
 public:
  /// T_msg: s, entry lifetime, > 0 (Table 4.3). Throws std::invalid_argument otherwise.
  explicit SwarmMap(double T_msg);

  /// Inserts or replaces the entry of e.agent_id. An entry older than the stored one (smaller seq, or
  /// same seq and smaller stamp) is ignored. Entries with a non-finite stamp or position are ignored.
  /// Returns true when the id was not in the map (the composition changed).
  bool update(const core::SwarmEntry& e);

  /// Removes the entries whose timeStamp is more than T_msg before t (t - stamp > T_msg).
  /// Returns how many were removed (the composition changed when > 0). expired, if not null,
  /// receives the removed entries (appended, in id order).
  std::size_t expire(double t, std::vector<core::SwarmEntry>* expired = nullptr);

  const core::SwarmEntry* find(core::AgentId id) const;
  using Entries = std::vector<std::pair<core::AgentId, core::SwarmEntry>>;
  /// (id, entry) pairs in increasing id order.
  const Entries& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  double T_msg() const { return T_msg_; }

 private:
  double T_msg_;
  Entries entries_;
};

}  // namespace swarmnav::agent
