#include "swarmnav/sim/indoor_runner.hpp"

#include "swarmnav/agent/indoor_agent.hpp"
#include "swarmnav/sim/indoor_metrics.hpp"
#include "swarmnav/sim/indoor_record.hpp"
#include "swarmnav/sim/indoor_world.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace swarmnav::sim {
namespace {

using agent::Vec2;
using core::AgentId;

constexpr std::size_t kMinParallelAgents = 64;  // below this the fork-join costs more than it saves

}  // namespace

void perceive_all_parallel(const Sensor& sensor, const std::vector<core::AgentId>& ids,
                           const std::vector<Eigen::Vector2d>& positions, const std::vector<char>* alive,
                           std::uint64_t tick, int threads, std::vector<core::Perception>& out) {
  if (threads < 1)
    throw std::invalid_argument("perceive_all_parallel: threads = " + std::to_string(threads) + " must be >= 1");
  if (ids.size() != positions.size())
    throw std::invalid_argument("perceive_all_parallel: ids and positions differ in size");
  WorkerPool pool(threads);
  sensor.perceive_all(ids, positions, alive, tick, out, nullptr, &pool);
}

struct IndoorRunner::Impl {
  IndoorSimConfig c;
  IndoorRunOptions opts;
  const agent::IndoorParams& P;
  std::chrono::steady_clock::time_point wall_start;
  const std::vector<AgentId>& ids;
  std::size_t N = 0;
  const std::vector<Vec2>& path;
  std::unique_ptr<IndoorWorld> world;
  std::vector<std::int32_t> index_of_id;
  std::vector<agent::IndoorAgent> agents;  // the leader (c.leader) and the followers; any may lead (failover)
  bool elect = false;                      // P.failover == Elect: the claims travel with the ranks
  std::vector<std::int32_t> rank_now, rank_next;
  std::vector<agent::IndoorClaim> claim_now, claim_next;  // broadcast at k - 1 / made at k (failover)
  std::vector<char> leading;                              // agent i led in its step of this tick
  std::size_t wp_agent = 0;                               // the leader whose way-point index is recorded
  // Per chunk: the ranks heard by the agent stepping; one cache line per chunk's vector (its end is
  // written for every sensed agent while another chunk runs on the other core).
  struct alignas(64) RankScratch {
    std::vector<std::int32_t> v;
    std::vector<agent::IndoorClaim> claims;
  };
  std::vector<RankScratch> chunk_ranks;
  // An ascending list of ids per agent, read by its neighbours during a parallel pass: one 64-byte
  // row per agent (a neighbour's list is one cache line to read); a longer list (a jammed swarm)
  // spills into `more`. No allocation once the spills have grown.
  struct alignas(64) IdRow {
    static constexpr std::size_t kCap = 15;
    std::uint32_t n = 0;
    AgentId id[kCap];
  };
  struct IdRows {
    std::vector<IdRow> rows;
    std::vector<std::vector<AgentId>> more;
    void reset(std::size_t n) {
      rows.assign(n, IdRow{});
      more.assign(n, {});
    }
    std::size_t size(std::size_t j) const { return rows[j].n; }
    const AgentId* ids(std::size_t j) const { return rows[j].n <= IdRow::kCap ? rows[j].id : more[j].data(); }
    /// Whether row j lists id (rows hold distinct ids, so membership is what a binary search of the
    /// ascending row answers).
    bool has(std::size_t j, AgentId id) const {
      const IdRow& r = rows[j];
      if (r.n > IdRow::kCap) return std::binary_search(more[j].begin(), more[j].end(), id);
#if defined(__SSE2__)
      // The whole 64-byte row in four compares (lane 0 is n, lanes 1..n the ids; the rest are
      // stale and masked off): no branch per id, which a short binary search mispredicts.
      const __m128i v = _mm_set1_epi32(static_cast<int>(id));
      const auto* q = reinterpret_cast<const __m128i*>(&r);
      unsigned m = 0;
      for (unsigned k = 0; k < 4; ++k)
        m |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_load_si128(q + k), v))))
             << (4 * k);
      return (m & (((1u << r.n) - 1u) << 1)) != 0;
#else
      return std::find(r.id, r.id + r.n, id) != r.id + r.n;
#endif
    }
    void set(std::size_t j, const std::vector<AgentId>& v) {
      IdRow& r = rows[j];
      r.n = static_cast<std::uint32_t>(v.size());
      if (r.n <= IdRow::kCap) std::copy(v.begin(), v.end(), r.id);
      else more[j].assign(v.begin(), v.end());
    }
    void copy_from(const IdRows& o, std::size_t j) {
      rows[j] = o.rows[j];
      if (rows[j].n > IdRow::kCap) more[j] = o.more[j];
    }
  };
  // Sigma agreement (IndoorParams::sigma_agreement): the edges each agent's own rules kept, as
  // broadcast at k - 1 (read by its neighbours during the pass) and at k (written by the agent).
  IdRows kept_now, kept_next;
  struct KeptLookup final : agent::PeerKept {
    KeptLookup(const Impl* impl, std::size_t i, const std::uint32_t* sensed) : im(impl), self(i), idx(sensed) {}
    bool kept(std::size_t k) const override {
      std::int32_t j = -1;
      if (idx) {
        j = static_cast<std::int32_t>(idx[k]);
      } else {
        const AgentId jd = im->perc[self].agents[k].id;
        j = jd < im->index_of_id.size() ? im->index_of_id[jd] : -1;
      }
      if (j < 0) return false;
      return im->kept_now.has(static_cast<std::size_t>(j), im->ids[self]);
    }
    const Impl* im;
    std::size_t self;
    const std::uint32_t* idx;
  };
  std::vector<core::Perception> perc;
  std::vector<agent::IndoorStep> out;
  std::vector<Vec2> u;
  const std::vector<FaultConfig>& faults;
  std::size_t next_fault = 0;
  std::unique_ptr<IndoorRecord> record;
  std::unique_ptr<WorkerPool> pool;
  std::unique_ptr<IndoorMonitor> monitor;
  std::uint64_t max_ticks = 0;
  std::uint64_t k = 0;
  bool over = false;
  WorkerPool::Chunk step_agents;
  WorkerPool::Chunk check_sigma;
  Sensor::RowDone perceive_and_step;  // the pass's row_done: steps agent i from its fresh row
  bool stepped = false;               // the agents already stepped from perc (in the pass that made it)
  std::vector<std::uint32_t> asym;
  // Each agent's G_sigma neighbours (ids, ascending) copied right after its step, so the symmetry
  // check reads one line per neighbour instead of the agent objects.
  IdRows sigma_rows;
  // Per-chunk integer partial sums of the tick's reductions (exact, so any chunking gives the same).
  struct ChunkStats {
    std::int32_t tick_max = 0;
    std::size_t sigma_deg = 0, alive = 0, asym = 0;
  };
  std::vector<ChunkStats> chunk_stats;
  SensingSummary summary;   // of the last perception pass, for the monitor
  bool perc_valid = false;  // perc and summary are those of the world's current state

  const std::vector<AgentId>& sigma_of(std::size_t i) const { return agents[i].sigma_neighbours(); }

  void write_ticks(std::uint64_t tick, bool with_input) {
    record->tick_rows(tick, *world, with_input, [&](std::size_t i) {
      return IndoorRow{u[i], out[i].has_target, out[i].target_rel, with_input ? out[i].rank : rank_now[i],
                       with_input ? leading[i] != 0 : agents[i].leading()};
    });
  }

  Impl(const IndoorSimConfig& config, const IndoorRunOptions& o)
      : c(checked(config)), opts(o), P(c.params), ids(c.ids), path(c.path_o), faults(c.faults) {
    if (opts.threads < 1)
      throw std::invalid_argument("IndoorRunner: threads = " + std::to_string(opts.threads) + " must be >= 1");
    wall_start = std::chrono::steady_clock::now();
    N = ids.size();
    world = std::make_unique<IndoorWorld>(c.map, P, ids, c.r0);
    if (c.noise.active()) world->set_perception_noise(PerceptionNoise(c.noise, c.noise_seed));
    const std::size_t leader = *world->index_of(c.leader);
    wp_agent = leader;

    // id -> index (ids are small positive integers: 1..N by the scenario convention).
    const AgentId max_id = *std::max_element(ids.begin(), ids.end());
    if (max_id >= 4 * N + 1024) throw std::invalid_argument("IndoorRunner: agent ids must be below 4*N+1024");
    index_of_id.assign(static_cast<std::size_t>(max_id) + 1, -1);
    for (std::size_t i = 0; i < N; ++i) index_of_id[ids[i]] = static_cast<std::int32_t>(i);

    // ---- agents ----
    elect = P.failover == agent::Failover::Elect;
    agents.reserve(N);
    for (std::size_t i = 0; i < N; ++i)
      agents.emplace_back(P, N, ids[i], i == leader,
                          i == leader || elect ? path : std::vector<Vec2>{});  // every agent holds the path with elect
    rank_now.assign(N, static_cast<std::int32_t>(N) - 1);                      // (5.26) followers start at N - 1
    rank_next.assign(N, 0);
    rank_now[leader] = 0;  // (5.23) the leader's rank
    claim_now.assign(N, agent::IndoorClaim{});
    if (elect) claim_now[leader] = agents[leader].claim();
    claim_next = claim_now;
    leading.assign(N, 0);
    leading[leader] = 1;
    leading_after.assign(N, 0);
    out.resize(N);
    u.assign(N, Vec2::Zero());
    asym.assign(N, 0);
    sigma_rows.reset(N);
    check_sigma = [this](int t, std::size_t b, std::size_t e) { count_asymmetric(t, b, e); };

    // ---- recording ----
    record = std::make_unique<IndoorRecord>(c, opts.out_dir);

    pool = std::make_unique<WorkerPool>(opts.threads);
    chunk_stats.resize(static_cast<std::size_t>(pool->chunks()));
    chunk_ranks.resize(static_cast<std::size_t>(pool->chunks()));
    kept_now.reset(N);
    kept_next.reset(N);
    summary.edge_radius = P.d_n;  // G_n (5.11-5.12) for the monitor
    monitor = std::make_unique<IndoorMonitor>(c.duration);
    max_ticks = static_cast<std::uint64_t>(std::ceil(c.duration / P.Ts)) + 1;
    step_agents = [this](int t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) step_agent(t, i, nullptr);
    };
    perceive_and_step = [this](int t, std::size_t i, const std::uint32_t* sensed) { step_agent(t, i, sensed); };
    if (opts.metrics_every_tick) {
      perceive_now_and_step();
      monitor->observe(*world, perc, summary);
    }
  }

  // Symmetry of sigma as the agents decided it (read-only over every agent's G_sigma list) and the
  // chunk's share of the tick's sums.
  void count_asymmetric(int t, std::size_t b, std::size_t e) {
    ChunkStats st;
    for (std::size_t i = b; i < e; ++i) {
      std::uint32_t n_asym = 0;
      if (world->alive(i)) {
        const AgentId* si = sigma_rows.ids(i);
        const std::size_t ns = sigma_rows.size(i);
        for (std::size_t q = 0; q < ns; ++q) {
          const AgentId jd = si[q];
          const std::int32_t j = jd < index_of_id.size() ? index_of_id[jd] : -1;
          if (j < 0) continue;
          if (!sigma_rows.has(static_cast<std::size_t>(j), ids[i])) ++n_asym;
        }
        ++st.alive;
        st.tick_max = std::max(st.tick_max, rank_now[i]);
        st.sigma_deg += ns;
        st.asym += n_asym;
      }
      asym[i] = n_asym;
    }
    chunk_stats[static_cast<std::size_t>(t)] = st;
  }

  // Perception of the world's current state (5.4-5.10) and its summary for the monitor, on the
  // pool's threads (bit for bit the world's own perceive_all).
  void perceive_now() {
    world->perceive_all(perc, &summary, pool.get());
    perc_valid = true;
    stepped = false;
  }
  // The same pass, with every agent's step of tick k (the world's current tick) done as soon as its
  // row is made (one fork-join instead of two). Only when nothing can change the perception before
  // the step: no fault is due at the start of tick k (a kill would redo the pass).
  void perceive_now_and_step() {
    const double t = static_cast<double>(world->tick()) * P.Ts;
    if (next_fault < faults.size() && faults[next_fault].t <= t + 1e-12) {
      perceive_now();
      return;
    }
    world->perceive_all(perc, &summary, pool.get(), &perceive_and_step);
    perc_valid = true;
    stepped = true;
  }

  // Agent i's step of this tick from perc[i] (ranks from k-1, 5.26); sensed[k] is the index of
  // perc[i].agents[k] when known (else looked up by id).
  void step_agent(int chunk, std::size_t i, const std::uint32_t* sensed) {
    if (!world->alive(i)) {
      u[i] = Vec2::Zero();
      rank_next[i] = rank_now[i];
      claim_next[i] = agent::IndoorClaim{};      // a dead agent sends nothing
      leading[i] = agents[i].leading() ? 1 : 0;  // its rows keep the state it died in
      if (P.sigma_agreement == agent::SigmaAgreement::Either) kept_next.copy_from(kept_now, i);
      out[i] = agent::IndoorStep{};
      out[i].rank = rank_now[i];
      return;
    }
    // Ranks heard from the sensed agents (communication follows sensing, one hop, 5.2.1), as
    // broadcast at the previous tick.
    auto& nr = chunk_ranks[static_cast<std::size_t>(chunk)].v;  // the chunk's scratch: used at once
    auto& nc = chunk_ranks[static_cast<std::size_t>(chunk)].claims;
    nr.clear();
    nc.clear();
    const auto& sensed_agents = perc[i].agents;
    if (sensed) {
      for (std::size_t q = 0; q < sensed_agents.size(); ++q) nr.push_back(rank_now[sensed[q]]);
      if (elect)
        for (std::size_t q = 0; q < sensed_agents.size(); ++q) nc.push_back(claim_now[sensed[q]]);
    } else {
      for (const auto& a : sensed_agents) {
        const std::int32_t j = a.id < index_of_id.size() ? index_of_id[a.id] : -1;
        nr.push_back(j >= 0 ? rank_now[static_cast<std::size_t>(j)] : agent::kRankUnknown);
        if (elect) nc.push_back(j >= 0 ? claim_now[static_cast<std::size_t>(j)] : agent::IndoorClaim{});
      }
    }
    // Whether a sensed agent's broadcast of k - 1 listed i among the edges its own rules kept, looked
    // up only for the edges i's own rules drop.
    const KeptLookup peer{this, i, sensed};
    // Its own position is read by a leading agent only (Algorithm 1; a follower does not know it, 5.2.4).
    agent::IndoorAgent& a = agents[i];
    leading[i] = a.leading() ? 1 : 0;
    out[i] = a.step(perc[i], nr, nc, world->positions()[i], &peer);
    if (P.sigma_agreement == agent::SigmaAgreement::Either) kept_next.set(i, a.own_kept());
    claim_next[i] = a.claim();
    u[i] = out[i].u;
    rank_next[i] = out[i].rank;
    sigma_rows.set(i, sigma_of(i));
  }

  bool recording_tick() const {
    return opts.record_every > 0 && k % static_cast<std::uint64_t>(opts.record_every) == 0;
  }

  bool step() {
    if (over) return false;
    const double t = static_cast<double>(k) * P.Ts;
    while (next_fault < faults.size() && faults[next_fault].t <= t + 1e-12) {
      const auto& fs = faults[next_fault++];
      if (auto idx = world->index_of(fs.agent)) {
        if (world->alive(*idx) && agents[*idx].leading()) record->leader_lost(t);
        world->set_alive(*idx, false);
        perc_valid = false;  // a dead agent neither senses nor is sensed
        record->event(t, fs.agent, "killed", "fault " + fs.kind);
      }
    }
    // Phase 1: every perception from the snapshot r(k) (the world's sensing model, on the threads),
    // usually made at the end of the previous step for the monitor, the agents' steps with it.
    if (!perc_valid) perceive_now_and_step();
    // Phase 2: every agent steps (ranks from k-1, 5.26), unless it did in the pass.
    if (!stepped) pool->run_chunks(N, step_agents, kMinParallelAgents);
    stepped = false;
    const bool rec = recording_tick();
    if (rec) write_ticks(k, true);  // r(k), before the world moves

    // Phase 3: integrate (5.1) and check the true state; in the same fork-join, the symmetry of
    // sigma as the agents decided it and the chunks' sums (they read neither positions nor inputs).
    for (auto& st : chunk_stats) st = ChunkStats{};
    world->step(u, pool.get(), &check_sigma);
    perc_valid = false;

    // Reductions: integer sums and a max over the chunks (exact in any order).
    std::int32_t tick_max = 0;
    std::size_t sigma_deg = 0, alive = 0, asymmetric = 0;
    for (const auto& st : chunk_stats) {
      tick_max = std::max(tick_max, st.tick_max);
      sigma_deg += st.sigma_deg;
      alive += st.alive;
      asymmetric += st.asym;
    }
    for (std::size_t i = 0; i < N && record->recording() && rec; ++i) {
      if (!world->alive(i)) continue;
      const auto& si = sigma_of(i);
      for (AgentId jd : si) {
        const std::int32_t j = jd < index_of_id.size() ? index_of_id[jd] : -1;
        if (j < 0) continue;
        const auto& sj = sigma_of(static_cast<std::size_t>(j));
        const bool back = std::binary_search(sj.begin(), sj.end(), ids[i]);
        if (ids[i] < jd || !back) record->edge(k, ids[i], jd);
      }
    }
    record->end_of_step(k, tick_max, sigma_deg, alive, asymmetric);
    if (elect) leader_changes(t);
    if (world->alive(wp_agent) && agents[wp_agent].leading()) {
      const std::size_t m = agents[wp_agent].waypoint_index();
      record->waypoint(t, ids[wp_agent], m, path[m]);
    }
    std::swap(rank_now, rank_next);
    std::swap(claim_now, claim_next);
    std::swap(kept_now, kept_next);
    ++k;
    if (opts.progress) opts.progress(k, max_ticks);
    if (!opts.metrics_every_tick) {
      if (k >= max_ticks) over = true;
      return !over;
    }
    // The perception of r(k+1), which the next step uses (and makes right there), gives the monitor
    // G_n, the closest pair and the wall distances without new pair searches or LOS tests.
    perceive_now_and_step();
    record->observed(monitor->observe(*world, perc, summary, pool.get()), *monitor, *world);
    if (monitor->done()) {
      const auto& o = monitor->outcome();
      if (o.success || c.stop_on_failure) over = true;
    }
    if (k >= max_ticks) over = true;  // the monitor's time limit decides before this
    return !over;
  }

  // Failover: who took the lead or stepped back in this tick's steps (events), the leader whose
  // way-point index is recorded (the lowest live leading index), and the recorder's failover
  // metrics (leaders from the steps of this tick, every live rank below N).
  void leader_changes(double t) {
    bool all_ranked = true;
    std::size_t first = N;
    for (std::size_t i = 0; i < N; ++i) {
      if (!world->alive(i)) continue;
      const agent::IndoorAgent& a = agents[i];
      if (a.took_lead())
        record->event(t, ids[i], "lead", "took the lead, target p" + std::to_string(a.waypoint_index() + 1));
      if (a.stepped_back()) record->event(t, ids[i], "yield", "heard the claim of a leader of lower id");
      if (a.leading() && first == N) first = i;
      if (rank_next[i] >= static_cast<std::int32_t>(N)) all_ranked = false;
    }
    if (first < N) wp_agent = first;
    record->leaders(t, agents_leading(), *world, all_ranked);
  }
  const std::vector<char>& agents_leading() {
    for (std::size_t i = 0; i < N; ++i) leading_after[i] = agents[i].leading() ? 1 : 0;
    return leading_after;
  }
  std::vector<char> leading_after;

  IndoorResult finish() {
    over = true;
    if (opts.record_every > 0) write_ticks(world->tick(), false);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return record->finish(*monitor, *world, wall, opts.metrics_every_tick);
  }
};

IndoorRunner::IndoorRunner(const IndoorSimConfig& c, const IndoorRunOptions& opts)
    : impl_(std::make_unique<Impl>(c, opts)) {}
IndoorRunner::~IndoorRunner() = default;
bool IndoorRunner::step() { return impl_->step(); }
IndoorResult IndoorRunner::finish() { return impl_->finish(); }
std::uint64_t IndoorRunner::tick() const { return impl_->k; }
std::size_t IndoorRunner::size() const { return impl_->N; }

IndoorResult run_indoor(const IndoorSimConfig& c, const IndoorRunOptions& opts) {
  IndoorRunner runner(c, opts);
  while (runner.step()) {
  }
  return runner.finish();
}

}  // namespace swarmnav::sim
