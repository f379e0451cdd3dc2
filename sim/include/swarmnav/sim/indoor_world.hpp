#pragma once
// The indoor world (thesis 5.2): N point agents with single-integrator dynamics in a 2D map of
// walls, the sensing model, and detection of collisions and wall contacts from the true state.
//
// Step k -> k+1 (5.1): r_i(k+1) = r_i(k) + u_i(k), |u_i(k)| <= u_max. Inputs longer than u_max are
// scaled back onto the bound; non-finite inputs are replaced by zero (both counted, never thrown).
// Every input is taken from one snapshot and applied together (two-phase update).
//
// Collisions (pair closer than d_c, against 5.2) and wall contacts (agent closer than d_o to a
// wall, against 5.3, or its motion segment crossing a wall) are detected after each step and
// recorded with the tick and agents; they are never resolved: agents pass through each other and
// walls are not solid. Dead agents (set_alive(i, false), e.g. a killed process) neither move, nor
// sense, nor are sensed, nor count in any check.
#include "swarmnav/agent/indoor_params.hpp"
#include "swarmnav/core/messages.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/sensing.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace swarmnav::sim {

/// Pair a < b (ids) closer than d_c at the end of `tick` (5.2 violated).
struct Collision {
  std::uint64_t tick = 0;
  core::AgentId a = 0, b = 0;
  double distance = 0.0;  ///< m
};

/// Agent closer than d_o to a wall at the end of `tick` (5.3 violated), or that crossed a wall
/// during the step that led to `tick`.
struct WallContact {
  std::uint64_t tick = 0;
  core::AgentId id = 0;
  double distance = 0.0;  ///< m, distance to the nearest wall after the step
  bool crossed = false;   ///< the motion segment r(k-1) -> r(k) intersects a wall
};

/// What one step (or the initial check) found.
struct StepReport {
  std::uint64_t tick = 0;                  ///< tick of the state checked (after the step)
  std::vector<Collision> collisions;       ///< sorted by (a, b)
  std::vector<WallContact> wall_contacts;  ///< sorted by id
  std::size_t clamped_inputs = 0;          ///< inputs scaled back to u_max
  std::size_t rejected_inputs = 0;         ///< non-finite inputs replaced by zero
};

class IndoorWorld {
 public:
  /// ids and r0 by agent index (same length, ids unique), r0 in the world frame (x north, y east).
  /// Throws std::invalid_argument naming the field on: sizes that differ, duplicate ids,
  /// non-finite positions, or parameters out of range (u_max > 0, d_c > 0, d_o >= 0, d_s > 0,
  /// d_l >= 0, d_n in (0, d_s]).
  IndoorWorld(Map map, const agent::IndoorParams& params, std::vector<core::AgentId> ids, std::vector<Vec2> r0);
  /// The same with the perceptions' report range (SensingParams::report_range): m, in [d_n, d_s]
  /// (throws std::invalid_argument otherwise); the constructor above uses d_n, because the agents'
  /// algorithm consumes only the sensed agents within d_n, N_i(G_n) (5.11-5.12: every term of
  /// (5.15)-(5.44) runs over N_i(G_n) or its subgraph G_sigma), so a row beyond d_n changes no
  /// step. d_s gives every sensed agent (5.7-5.8).
  IndoorWorld(Map map, const agent::IndoorParams& params, std::vector<core::AgentId> ids, std::vector<Vec2> r0,
              double report_range);

  const Map& map() const { return map_; }
  const agent::IndoorParams& params() const { return p_; }
  const Sensor& sensor() const { return sensor_; }
  /// Measurement errors of the perceptions (Sensor::set_noise); the metrics stay exact.
  void set_perception_noise(const PerceptionNoise& noise) { sensor_.set_noise(noise); }
  /// m, the perceptions' report range (SensingParams::report_range), in [d_n, d_s].
  double report_range() const { return sensor_.params().report_range; }

  std::size_t size() const { return r_.size(); }
  const std::vector<core::AgentId>& ids() const { return ids_; }
  std::optional<std::size_t> index_of(core::AgentId id) const;
  /// True positions r_i(k), m, world frame, by index.
  const std::vector<Vec2>& positions() const { return r_; }
  /// Inputs u_i(k-1) applied by the last step (after clamping), m per step, by index.
  const std::vector<Vec2>& last_inputs() const { return u_; }
  bool alive(std::size_t i) const { return alive_[i] != 0; }
  const std::vector<char>& alive_flags() const { return alive_; }
  std::size_t alive_count() const;
  void set_alive(std::size_t i, bool alive) { alive_.at(i) = alive ? 1 : 0; }

  std::uint64_t tick() const { return k_; }
  double time() const { return static_cast<double>(k_) * p_.Ts; }  ///< s, k*Ts

  /// Perception of every agent at the current tick (5.2.4), out[i] for agent index i (a dead
  /// agent gets an empty perception). Sensed agents within the report range (d_n unless the
  /// constructor said otherwise), sorted by id, positions relative.
  void perceive_all(std::vector<core::Perception>& out) const;
  /// The same perception (bit for bit) and the pass's summary for the metrics (summary may be
  /// null; summary->edge_radius is read), on par's threads if par is not null
  /// (Sensor::perceive_all).
  void perceive_all(std::vector<core::Perception>& out, SensingSummary* summary, ParallelFor* par) const;
  /// The same, calling row_done for each agent as its row is complete (Sensor::perceive_all).
  void perceive_all(std::vector<core::Perception>& out, SensingSummary* summary, ParallelFor* par,
                    const Sensor::RowDone* row_done) const;
  /// Perception of agent i alone at the current tick.
  core::Perception perceive(std::size_t i) const;

  /// (5.1): applies u (by index, m per step, world frame) to every live agent, advances the tick,
  /// then checks collisions and wall contacts. u.size() must equal size() (else
  /// std::invalid_argument: a caller bug, not a control-loop condition).
  StepReport step(const std::vector<Vec2>& u);
  /// The same step (same report, bit for bit) with the per-agent wall-contact checks split over
  /// par's chunks (par may be null).
  StepReport step(const std::vector<Vec2>& u, ParallelFor* par);
  /// The same step, with the integration (5.1) split over par's chunks too and `also` (if not
  /// null) called for each chunk in the same fork-join, right after that chunk's agents moved and
  /// were checked: a runner's own per-agent work that reads neither positions nor inputs (it runs
  /// while other chunks move). `also` must not throw.
  StepReport step(const std::vector<Vec2>& u, ParallelFor* par, const ParallelFor::Chunk* also);
  /// Collision and wall-contact check of the current state without moving (e.g. at k = 0).
  StepReport check() const;

  /// Totals since construction (counted per tick and per pair / agent).
  std::size_t collision_count() const { return collisions_total_; }
  std::size_t wall_contact_count() const { return contacts_total_; }
  std::size_t wall_crossing_count() const { return crossings_total_; }
  /// First violations seen (nullopt while none).
  const std::optional<Collision>& first_collision() const { return first_collision_; }
  const std::optional<WallContact>& first_wall_contact() const { return first_contact_; }

 private:
  StepReport check_state(const std::vector<Vec2>* previous, ParallelFor* par) const;
  void wall_chunk(int chunk, std::size_t begin, std::size_t end) const;
  void move_chunk(int chunk, std::size_t begin, std::size_t end);
  void find_collisions(StepReport& rep) const;
  void find_collisions_chunked(StepReport& rep, ParallelFor* par) const;
  void gather_contacts(StepReport& rep) const;

  Map map_;
  agent::IndoorParams p_;
  Sensor sensor_;
  std::vector<core::AgentId> ids_;
  std::vector<Vec2> r_;
  std::vector<Vec2> u_;
  std::vector<char> alive_;
  std::uint64_t k_ = 0;
  std::size_t collisions_total_ = 0, contacts_total_ = 0, crossings_total_ = 0;
  std::optional<Collision> first_collision_;
  std::optional<WallContact> first_contact_;
  mutable SpatialGrid grid_;
  std::vector<Vec2> previous_;
  mutable std::vector<std::vector<WallContact>> contact_chunks_;   // per-chunk scratch of check_state
  mutable std::vector<std::vector<Collision>> collision_chunks_;   // per-chunk scratch of the pair check
  mutable const std::vector<Vec2>* check_previous_ = nullptr;      // check_state's input for its chunks
  const std::vector<Vec2>* step_inputs_ = nullptr;                 // step's input for its chunks
  std::vector<std::pair<std::size_t, std::size_t>> input_counts_;  // per chunk: clamped, rejected
};

}  // namespace swarmnav::sim
