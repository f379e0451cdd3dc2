#pragma once
// The injected channel model, applied by each receiver on top of whatever bus carries the entries
// (MemoryBus or DdsBus), so that a run gives the same deliveries over every bus (docs/TRANSPORT.md
// section 1; thesis 4.2 for the hop delay, 5.2.1 for the indoor one-hop rule).
//
// ReceiverChannel (outdoor, thesis 4.2):
// - entry.seq is the send tick s (lockstep: the sim tick at which the sender made the entry).
// - For every send tick s the receiver builds the communication graph of that tick: its nodes are
//   the senders of the raw entries of tick s (at the positions they carry) plus the receiver itself
//   at its own position of tick s (set_own(s, r_o); if tick s was not set, the latest earlier own
//   position). Two agents are one hop apart when their distance is below d_com (4.2: "the physical
//   distance between them remains below the communication range"). hops(self, j) is the BFS
//   distance in that graph; it is symmetric because every receiver builds the graph of tick s from
//   the same positions.
// - A message from a sender unreachable at tick s is never delivered.
// - Delay tau_ij = hops(i, j) * tau_com (4.2) + jitter * N(0, 1), clamped >= 0.
// - Delivery tick = s + max(1, ceil(tau / Ts - 1e-9)). At least one tick: the swarm updates in two
//   phases, so an entry made at tick s can at the earliest be used at tick s + 1. The 1e-9 keeps
//   tau = n*Ts from rounding up to n + 1 ticks.
// - Loss: each message is lost with probability `loss`; with burst_length > 1 the losses of one
//   link (receiver, sender) follow a two-state Gilbert chain over send ticks whose stationary loss
//   rate is `loss` and whose mean run of consecutive losses is burst_length (see LinkLoss).
// - Randomness (loss, jitter) comes from a counter-based hash of (seed, receiver, sender, s): the
//   deliveries never depend on the order in which entries arrive, nor on the bus.
// - The graph of tick s is evaluated at the first deliver(k) with k > s. Entries of tick s pushed
//   after that ("late", only possible over an asynchronous bus) are scheduled against the graph of
//   tick s completed with their own position, and come out at the next deliver() if already due.
//   Lockstep runs over DDS must therefore push every entry of tick k-1 before deliver(k) (DdsBus
//   holds tick k back until it has them).
// - deliver(k) returns every entry due at or before k not yet returned, sorted by (send tick,
//   sender id). Entries from the receiver itself and duplicates (same sender, same s) are ignored.
//
// SensedChannel (indoor, thesis 5.2.1 "agents can communicate with all detected agents; only
// one-hop communication"): an entry of tick s from j is delivered at tick s + 1 if and only if the
// receiver sensed j at tick s (set_sensed(s, ids)); the same loss model applies; tau_com, jitter and
// d_com are not used.
//
// Partitions (fault kind `partition`, ReceiverChannel::add_partition): a message sent at a tick s
// of a partition's window [from, to) between its group and the rest (exactly one of sender and
// receiver in the group) is dropped after the loss draw (so the draws of the other messages stay
// those of the run without it). Hop counts, and so the delays inside a group, are those of the
// whole communication graph.
//
// Neither class throws after construction (control loops never throw): non-finite positions make a
// node unreachable, stray inputs are counted in stats().
#include "swarmnav/core/channel_params.hpp"
#include "swarmnav/core/messages.hpp"

#include <cstdint>
#include <map>
#include <vector>

namespace swarmnav::transport {

/// Counters of what a channel did with the raw entries it was given.
struct ChannelStats {
  std::uint64_t pushed = 0;       ///< raw entries accepted (not own, not duplicate)
  std::uint64_t delivered = 0;    ///< entries returned by deliver()
  std::uint64_t lost = 0;         ///< dropped by the loss model
  std::uint64_t unreachable = 0;  ///< dropped: no path in the graph of the send tick (or not sensed)
  std::uint64_t duplicate = 0;    ///< ignored: same sender and send tick already pushed
  std::uint64_t late = 0;         ///< pushed after their send tick was evaluated
  std::uint64_t too_late = 0;     ///< dropped: their send tick was already forgotten
  std::uint64_t no_own = 0;       ///< dropped: the receiver had no own position at or before the send tick
  std::uint64_t partitioned = 0;  ///< dropped: sender and receiver on two sides of a partition
};

/// A partition of the swarm: messages between `group` and the other agents sent at a tick in
/// [from, to) are dropped (scenario fault kind partition).
struct Partition {
  std::uint64_t from = 0;            ///< first send tick cut
  std::uint64_t to = 0;              ///< first send tick after the window
  std::vector<core::AgentId> group;  ///< one side, the other is everyone else
  /// Whether a message from a to b (or b to a) sent at tick s is cut.
  bool cuts(core::AgentId a, core::AgentId b, std::uint64_t s) const;
};

/// A pause of an agent (scenario fault kind pause, a frozen companion computer): in the ticks
/// [from, to) it neither steps nor sends, and what is sent in them never reaches it.
struct Pause {
  core::AgentId agent = 0;  ///< the agent frozen
  std::uint64_t from = 0;   ///< first tick frozen
  std::uint64_t to = 0;     ///< first tick after the pause
  bool covers(std::uint64_t k) const { return k >= from && k < to; }
};

/// Counter-based hash of (seed, a, b, c, stream) -> 64 uniform bits (splitmix64 finalizer chained).
std::uint64_t channel_hash(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t stream);
/// The hash mapped to a uniform double in [0, 1) (53 bits).
double channel_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t stream);

/// Hop counts from `source` in the graph whose edges join points closer than d_com (strictly).
/// Result[i] = number of hops, or -1 if unreachable (non-finite points are never reachable,
/// except the source itself when finite).
std::vector<int> hop_counts(const std::vector<core::Vec3>& r_o, std::size_t source, double d_com);

/// Loss process of one link (receiver, sender) over send ticks s = 0, 1, 2, ...
/// - burst_length == 1: independent losses, lost(s) iff U(s) < p.
/// - burst_length  > 1: Gilbert chain, lost(s) = (state(s) == Bad); state(0) is Bad iff U(0) < p;
///   P(Bad -> Bad) = 1 - 1/L (mean run of losses L = burst_length),
///   P(Good -> Bad) = q = p / (L (1 - p)) so that the stationary loss rate q / (q + 1/L) is p.
///   Requires q <= 1, i.e. L >= p / (1 - p).
/// - p == 1: every message is lost.
/// U(s) = channel_uniform(seed, receiver, sender, s, 0). Queries in increasing s are O(1) per tick
/// step; a query for an earlier s recomputes from s = 0 (same answer, only slower).
class LinkLoss {
 public:
  LinkLoss(double p, double burst_length, std::uint64_t seed, core::AgentId receiver, core::AgentId sender);
  bool lost(std::uint64_t s);

 private:
  bool step(bool bad, std::uint64_t s) const;
  double p_;
  double stay_bad_;  // 1 - 1/L
  double to_bad_;    // q
  bool independent_;
  std::uint64_t seed_;
  core::AgentId receiver_, sender_;
  bool cached_ = false;
  std::uint64_t cache_s_ = 0;
  bool cache_bad_ = false;
};

/// Throws std::invalid_argument naming the field and value if p (or Ts) is out of range.
void validate(const core::ChannelParams& p, double Ts);

/// Outdoor receiver-side channel (see the file comment).
class ReceiverChannel {
 public:
  /// Ts: s, sampling period, > 0. seed: the run's seed. Throws std::invalid_argument on bad params.
  ReceiverChannel(core::AgentId self, const core::ChannelParams& p, double Ts, std::uint64_t seed);

  /// A raw entry as received from the bus (any order, any time).
  void push(const core::SwarmEntry& raw);
  /// The receiver's own world NED position at tick `tick` (call before deliver(tick + 1)).
  void set_own(std::uint64_t tick, const core::Vec3& r_o);
  /// Entries due at or before tick k, sorted by (send tick, sender id); each is returned once.
  std::vector<core::SwarmEntry> deliver(std::uint64_t k);
  /// Cuts the messages across `p` from now on (call before the window's first deliver()).
  void add_partition(Partition p) { partitions_.push_back(std::move(p)); }

  const ChannelStats& stats() const { return stats_; }
  /// Delay in ticks for a message of `hops` hops sent by `sender` at tick s (jitter included),
  /// i.e. delivery tick - s. Exposed for tests and reports.
  std::uint64_t delay_ticks(core::AgentId sender, std::uint64_t s, int hops) const;

 private:
  struct TickData {
    std::map<core::AgentId, core::SwarmEntry> raw;  // by sender id
  };
  void evaluate(std::uint64_t s, TickData& td);
  void schedule(std::uint64_t s, const core::SwarmEntry& e, int hops);
  bool own_at(std::uint64_t s, core::Vec3& r_o) const;
  std::vector<int> hops_of_tick(std::uint64_t s, const TickData& td, const core::Vec3& own) const;
  LinkLoss& link(core::AgentId sender);
  void prune(std::uint64_t k);

  core::AgentId self_;
  core::ChannelParams p_;
  double Ts_;
  std::uint64_t seed_;
  std::map<std::uint64_t, TickData> ticks_;
  std::map<std::uint64_t, core::Vec3> own_;
  std::map<std::uint64_t, std::vector<core::SwarmEntry>> pending_;  // by delivery tick
  std::map<core::AgentId, LinkLoss> links_;
  std::vector<Partition> partitions_;
  std::uint64_t forgotten_before_ = 0;  // ticks < this were pruned
  std::uint64_t evaluated_before_ = 0;  // ticks < this had their graph evaluated
  ChannelStats stats_;
};

/// Indoor receiver-side channel: one hop to sensed agents only, one tick delay (see file comment).
class SensedChannel {
 public:
  SensedChannel(core::AgentId self, const core::ChannelParams& p, double Ts, std::uint64_t seed);

  void push(const core::SwarmEntry& raw);
  /// The ids the receiver senses at tick `tick` (any order; call before deliver(tick + 1)).
  void set_sensed(std::uint64_t tick, std::vector<core::AgentId> ids);
  std::vector<core::SwarmEntry> deliver(std::uint64_t k);

  const ChannelStats& stats() const { return stats_; }

 private:
  struct TickData {
    std::map<core::AgentId, core::SwarmEntry> raw;
  };
  void consider(std::uint64_t s, const core::SwarmEntry& e);
  LinkLoss& link(core::AgentId sender);
  void prune(std::uint64_t k);

  core::AgentId self_;
  core::ChannelParams p_;
  std::uint64_t seed_;
  std::map<std::uint64_t, TickData> ticks_;
  std::map<std::uint64_t, std::vector<core::AgentId>> sensed_;  // sorted ids per tick
  std::map<std::uint64_t, std::vector<core::SwarmEntry>> pending_;
  std::map<core::AgentId, LinkLoss> links_;
  std::uint64_t forgotten_before_ = 0;
  std::uint64_t evaluated_before_ = 0;
  ChannelStats stats_;
};

}  // namespace swarmnav::transport
