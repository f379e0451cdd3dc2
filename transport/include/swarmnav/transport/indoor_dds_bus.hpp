#pragma once
// IndoorDdsBus: the Bus over Fast DDS for indoor runs, with a neighbourhood fan-out of the
// swarm-map entries (docs/TRANSPORT.md "Indoor fan-out"). Same topics, types and XML profiles as
// DdsBus; the differences:
//
// - Entries travel in spatial-cell partitions. The plane is cut into square cells of side `cell`
//   (m); partition "c<ix>_<iy>" is cell (ix, iy) = floor(r / cell). An agent's entry publisher is
//   in the partition of its own cell, kept while the agent stays within `hysteresis` of that cell;
//   its entry subscriber is in every cell meeting that cell's box grown by `radius` (so both change
//   together, a few times per run). Positions are the agent's own state from the sim (transport
//   knowledge, never given to the algorithm). With radius >= d_s + 2 hysteresis + 2 u_max, every
//   agent sensed at tick k (closer than d_s) writes in a subscribed cell, so the SensedChannel gets
//   every entry it may deliver; agents further away are never heard (the fan-out follows the
//   neighbourhood, not all-to-all).
// - Entry writers and readers are TRANSIENT_LOCAL (writer history 4): a reader that starts matching
//   a writer because one of them changed cell receives the writer's last entries, so a match that
//   completes after the entry was written loses nothing.
// - Lockstep hold (agent role): tick k is released once the own state and the perception of tick k
//   arrived and the entry of tick k-1 of every agent in that perception (those are exactly the
//   entries the indoor node uses at k) has arrived, or after hold_timeout (counted).
// - The sim's event reader keeps 4096 samples (one report per agent per tick).
// - Liveliness (MANUAL_BY_TOPIC) lease of the agents' entry and command writers: 2 s, not the
//   profile's 0.5 s (a starved process on a loaded 2-core machine was declared failed).
//
// Not thread-safe: one thread calls everything.
#include "swarmnav/transport/bus.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace swarmnav::transport {

struct IndoorDdsConfig {
  DdsConfig dds{};            ///< participant, profiles, discovery, hold_timeout (lockstep only)
  double cell = 1.0;          ///< m, side of a partition cell, > 0
  double radius = 2.6;        ///< m, half-side of the subscribed square, > 0 (>= d_s + 2 hysteresis + u_max)
  double hysteresis = 0.25;   ///< m, movement before a partition change, >= 0
  bool neighbourhood = true;  ///< false: one partition for everyone (all-to-all, for comparisons)
};

class IndoorDdsBus final : public Bus {
 public:
  /// Throws std::runtime_error if an entity cannot be created, std::invalid_argument on a bad config.
  IndoorDdsBus(BusRole role, IndoorDdsConfig cfg);
  ~IndoorDdsBus() override;
  IndoorDdsBus(const IndoorDdsBus&) = delete;
  IndoorDdsBus& operator=(const IndoorDdsBus&) = delete;

  void publish_entry(const SwarmEntry& e) override;
  void publish_command(const Command& c) override;
  void publish_state(const AgentState& s) override;
  void publish_perception(const Perception& p) override;
  void publish_tick(const Tick& t) override;
  void publish_event(const RunEvent& e) override;

  void take_entries(std::vector<SwarmEntry>& out) override;
  void take_commands(std::vector<Command>& out) override;
  void take_states(std::vector<AgentState>& out) override;
  void take_perceptions(std::vector<Perception>& out) override;
  void take_ticks(std::vector<Tick>& out) override;
  void take_events(std::vector<RunEvent>& out) override;

  bool wait(double timeout_s);
  void assert_liveliness();
  DdsBus::Matched matched() const;
  std::vector<AgentId> take_lost();
  std::uint64_t hold_timeouts() const;

  /// Agent role: entry samples taken from the reader (all of them, replays included).
  std::uint64_t entries_taken() const;
  /// Agent role: how many times the writer / reader partitions were changed.
  std::uint64_t partition_changes() const;
  /// Agent role: the current reader partitions (tests, logs).
  std::vector<std::string> reader_partitions() const;

  /// Agent role: which entries the last hold that timed out was missing ("" if none since last call).
  std::string take_hold_report();

  /// Partition name of the cell containing r (r in m, world frame).
  static std::string cell_name(double x, double y, double cell);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmnav::transport
