#include "swarmnav/sim/indoor_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace swarmnav::sim {
namespace {

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

constexpr std::size_t kMinParallelAgents = 64;  // below this one chunk: the fork-join costs more

void require(bool ok, const char* field, double value, const char* range) {
  if (!ok)
    throw std::invalid_argument(std::string("indoor world ") + field + ": must be " + range + " (got " +
                                std::to_string(value) + ")");
}

const agent::IndoorParams& checked(const agent::IndoorParams& p) {
  auto fin = [](double v) { return std::isfinite(v); };
  require(fin(p.Ts) && p.Ts > 0.0, "Ts", p.Ts, "> 0 s");
  require(fin(p.u_max) && p.u_max > 0.0, "u_max", p.u_max, "> 0 m");
  require(fin(p.d_c) && p.d_c > 0.0, "d_c", p.d_c, "> 0 m");
  require(fin(p.d_o) && p.d_o >= 0.0, "d_o", p.d_o, ">= 0 m");
  require(fin(p.d_s) && p.d_s > 0.0, "d_s", p.d_s, "> 0 m");
  require(fin(p.d_l) && p.d_l >= 0.0, "d_l", p.d_l, ">= 0 m");
  require(fin(p.d_n) && p.d_n > 0.0 && p.d_n <= p.d_s, "d_n", p.d_n, "in (0, d_s] m");
  return p;
}

// The perceptions' report range: at least d_n (the agents' G_n, 5.11-5.12, must be whole), at
// most d_s (nothing is sensed beyond it, 5.7).
double checked_report_range(double report_range, const agent::IndoorParams& p) {
  require(std::isfinite(report_range) && report_range >= p.d_n && report_range <= p.d_s, "report_range", report_range,
          "in [d_n, d_s] m");
  return report_range;
}

}  // namespace

IndoorWorld::IndoorWorld(Map map, const agent::IndoorParams& params, std::vector<core::AgentId> ids,
                         std::vector<Vec2> r0)
    : IndoorWorld(std::move(map), params, std::move(ids), std::move(r0), params.d_n) {}

IndoorWorld::IndoorWorld(Map map, const agent::IndoorParams& params, std::vector<core::AgentId> ids,
                         std::vector<Vec2> r0, double report_range)
    : map_(std::move(map)),
      p_(checked(params)),
      sensor_(map_, SensingParams{params.d_s, params.d_l, checked_report_range(report_range, params)}),
      ids_(std::move(ids)),
      r_(std::move(r0)),
      grid_(params.d_c) {
  if (ids_.size() != r_.size())
    throw std::invalid_argument("indoor world r0: " + std::to_string(r_.size()) + " positions for " +
                                std::to_string(ids_.size()) + " ids");
  std::set<core::AgentId> seen;
  for (auto id : ids_)
    if (!seen.insert(id).second) throw std::invalid_argument("indoor world ids: duplicate id " + std::to_string(id));
  for (std::size_t i = 0; i < r_.size(); ++i)
    if (!finite(r_[i]))
      throw std::invalid_argument("indoor world r0: non-finite position of agent " + std::to_string(ids_[i]));
  u_.assign(r_.size(), Vec2::Zero());
  alive_.assign(r_.size(), 1);
}

std::optional<std::size_t> IndoorWorld::index_of(core::AgentId id) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == id) return i;
  return std::nullopt;
}

std::size_t IndoorWorld::alive_count() const {
  return static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), 1));
}

void IndoorWorld::perceive_all(std::vector<core::Perception>& out) const {
  sensor_.perceive_all(ids_, r_, &alive_, k_, out);
}

void IndoorWorld::perceive_all(std::vector<core::Perception>& out, SensingSummary* summary, ParallelFor* par) const {
  sensor_.perceive_all(ids_, r_, &alive_, k_, out, summary, par);
}

void IndoorWorld::perceive_all(std::vector<core::Perception>& out, SensingSummary* summary, ParallelFor* par,
                               const Sensor::RowDone* row_done) const {
  sensor_.perceive_all(ids_, r_, &alive_, k_, out, summary, par, row_done);
}

core::Perception IndoorWorld::perceive(std::size_t i) const { return sensor_.perceive_one(i, ids_, r_, &alive_, k_); }

StepReport IndoorWorld::step(const std::vector<Vec2>& u) { return step(u, nullptr); }

StepReport IndoorWorld::step(const std::vector<Vec2>& u, ParallelFor* par) { return step(u, par, nullptr); }

StepReport IndoorWorld::step(const std::vector<Vec2>& u, ParallelFor* par, const ParallelFor::Chunk* also) {
  if (u.size() != r_.size())
    throw std::invalid_argument("indoor world step: " + std::to_string(u.size()) + " inputs for " +
                                std::to_string(r_.size()) + " agents");
  const std::size_t T = par ? static_cast<std::size_t>(std::max(1, par->chunks())) : 1;
  if (contact_chunks_.size() < T) contact_chunks_.resize(T);
  if (input_counts_.size() < T) input_counts_.resize(T);
  for (auto& c : contact_chunks_) c.clear();
  for (auto& c : input_counts_) c = {0, 0};
  previous_.resize(r_.size());
  step_inputs_ = &u;
  check_previous_ = &previous_;
  ++k_;
  // Every input comes from the caller's one snapshot u(k); agent i's new position depends only on
  // its own r_i(k) and u_i(k), so the agents integrate (5.1) and check their wall contacts (5.3) in
  // chunks, then the pairs (5.2) are checked on the new state.
  const ParallelFor::Chunk move = [this, also](int t, std::size_t b, std::size_t e) {
    move_chunk(t, b, e);
    wall_chunk(t, b, e);
    if (also) (*also)(t, b, e);
  };
  if (par) par->run(r_.size(), move, kMinParallelAgents);
  else move(0, 0, r_.size());
  StepReport rep;
  rep.tick = k_;
  if (par && T > 1 && r_.size() >= kMinParallelAgents) find_collisions_chunked(rep, par);
  else find_collisions(rep);
  for (std::size_t t = 0; t < T; ++t) {
    rep.clamped_inputs += input_counts_[t].first;
    rep.rejected_inputs += input_counts_[t].second;
  }
  gather_contacts(rep);
  collisions_total_ += rep.collisions.size();
  contacts_total_ += rep.wall_contacts.size();
  for (const auto& c : rep.wall_contacts) crossings_total_ += c.crossed ? 1 : 0;
  if (!first_collision_ && !rep.collisions.empty()) first_collision_ = rep.collisions.front();
  if (!first_contact_ && !rep.wall_contacts.empty()) first_contact_ = rep.wall_contacts.front();
  return rep;
}

// (5.1) for the agents [begin, end): u_i(k) bounded to u_max (non-finite: zero; dead: zero), then
// r_i(k+1) = r_i(k) + u_i(k).
void IndoorWorld::move_chunk(int chunk, std::size_t begin, std::size_t end) {
  const auto& u = *step_inputs_;
  auto& counts = input_counts_[static_cast<std::size_t>(chunk)];
  for (std::size_t i = begin; i < end; ++i) {
    Vec2 ui = alive_[i] ? u[i] : Vec2::Zero();
    if (!finite(ui)) {
      ui.setZero();
      ++counts.second;
    }
    const double n = ui.norm();
    if (n > p_.u_max) {
      ui *= p_.u_max / n;  // |u_i(k)| <= u_max
      ++counts.first;
    }
    u_[i] = ui;
    previous_[i] = r_[i];
    r_[i] += ui;
  }
}

StepReport IndoorWorld::check() const { return check_state(nullptr, nullptr); }

// Wall contacts (5.3) of the agents [begin, end): closer than d_o to a wall, or the step's motion
// crossed a wall; into the chunk's list, ascending index.
void IndoorWorld::wall_chunk(int chunk, std::size_t begin, std::size_t end) const {
  auto& out = contact_chunks_[static_cast<std::size_t>(chunk)];
  const std::vector<Vec2>* previous = check_previous_;
  const auto& walls = sensor_.wall_grid().walls();
  for (std::size_t i = begin; i < end; ++i) {
    if (!alive_[i]) continue;
    double d = std::numeric_limits<double>::infinity();
    const Box near{r_[i].array() - p_.d_o, r_[i].array() + p_.d_o};
    sensor_.wall_grid().for_each_candidate(
        near, [&](std::size_t w) { d = std::min(d, point_segment_distance(r_[i], walls[w])); });
    bool crossed = false;
    if (previous) {
      const Segment motion{(*previous)[i], r_[i]};
      sensor_.wall_grid().for_each_candidate(bounding_box(motion), [&](std::size_t w) {
        if (!crossed && segments_intersect(motion, walls[w])) crossed = true;
      });
    }
    if (d < p_.d_o || crossed) {
      if (!std::isfinite(d)) d = sensor_.wall_distance(r_[i]);
      out.push_back({k_, ids_[i], d, crossed});
    }
  }
}

// Collisions (5.2): pairs strictly closer than d_c, sorted by (a, b).
void IndoorWorld::find_collisions(StepReport& rep) const {
  grid_.build(r_, &alive_);
  const double dc2 = p_.d_c * p_.d_c;
  grid_.for_each_pair(p_.d_c, [&](std::size_t i, std::size_t j, double d2) {
    if (d2 < dc2) rep.collisions.push_back({k_, std::min(ids_[i], ids_[j]), std::max(ids_[i], ids_[j]), std::sqrt(d2)});
  });
  std::sort(rep.collisions.begin(), rep.collisions.end(),
            [](const Collision& a, const Collision& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
}

// The same collisions, each agent i looking for j > i in the cells around it on par's chunks (the
// grid's cells are >= d_c), concatenated and sorted by (a, b): the same list, as the pairs are
// distinct and d2 = |r_i - r_j|^2 has the same bits from either side.
void IndoorWorld::find_collisions_chunked(StepReport& rep, ParallelFor* par) const {
  grid_.build(r_, &alive_);
  const std::size_t T = static_cast<std::size_t>(std::max(1, par->chunks()));
  if (collision_chunks_.size() < T) collision_chunks_.resize(T);
  for (auto& c : collision_chunks_) c.clear();
  const double dc2 = p_.d_c * p_.d_c;
  const ParallelFor::Chunk pairs = [&](int t, std::size_t b, std::size_t e) {
    auto& out = collision_chunks_[static_cast<std::size_t>(t)];
    for (std::size_t i = b; i < e; ++i) {
      if (!alive_[i] || !finite(r_[i])) continue;
      grid_.for_each_near(r_[i], [&](std::size_t j) {
        if (j <= i) return;
        const double d2 = (r_[i] - r_[j]).squaredNorm();
        if (d2 < dc2) out.push_back({k_, std::min(ids_[i], ids_[j]), std::max(ids_[i], ids_[j]), std::sqrt(d2)});
      });
    }
  };
  par->run(r_.size(), pairs, 0);
  for (const auto& c : collision_chunks_) rep.collisions.insert(rep.collisions.end(), c.begin(), c.end());
  std::sort(rep.collisions.begin(), rep.collisions.end(),
            [](const Collision& a, const Collision& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
}

// The chunks' wall contacts concatenated in chunk order (= by index), sorted by id.
void IndoorWorld::gather_contacts(StepReport& rep) const {
  for (const auto& c : contact_chunks_) rep.wall_contacts.insert(rep.wall_contacts.end(), c.begin(), c.end());
  std::sort(rep.wall_contacts.begin(), rep.wall_contacts.end(),
            [](const WallContact& a, const WallContact& b) { return a.id < b.id; });
}

StepReport IndoorWorld::check_state(const std::vector<Vec2>* previous, ParallelFor* par) const {
  StepReport rep;
  rep.tick = k_;
  find_collisions(rep);
  // Wall contacts (5.3), per agent on the chunks.
  const std::size_t T = par ? static_cast<std::size_t>(std::max(1, par->chunks())) : 1;
  if (contact_chunks_.size() < T) contact_chunks_.resize(T);
  for (auto& c : contact_chunks_) c.clear();
  check_previous_ = previous;
  const ParallelFor::Chunk walls_chunk = [this](int t, std::size_t b, std::size_t e) { wall_chunk(t, b, e); };
  if (par) par->run(r_.size(), walls_chunk, kMinParallelAgents);
  else walls_chunk(0, 0, r_.size());
  gather_contacts(rep);
  return rep;
}

}  // namespace swarmnav::sim
