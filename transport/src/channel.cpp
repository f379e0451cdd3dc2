#include "swarmnav/transport/channel.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace swarmnav::transport {

namespace {

constexpr std::uint64_t kKeepTicks = 64;  // evaluated ticks kept for late entries
constexpr std::uint64_t kStreamLoss = 0;
constexpr std::uint64_t kStreamJitter1 = 1;
constexpr std::uint64_t kStreamJitter2 = 2;
constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

[[noreturn]] void bad(const std::string& field, double value, const std::string& why) {
  throw std::invalid_argument("channel: " + field + " = " + std::to_string(value) + " " + why);
}

bool finite(const core::Vec3& v) { return v.allFinite(); }

bool by_tick_then_sender(const core::SwarmEntry& a, const core::SwarmEntry& b) {
  return a.seq != b.seq ? a.seq < b.seq : a.agent_id < b.agent_id;
}

std::vector<core::SwarmEntry> take_due(std::map<std::uint64_t, std::vector<core::SwarmEntry>>& pending,
                                       std::uint64_t k) {
  std::vector<core::SwarmEntry> out;
  auto end = pending.upper_bound(k);
  for (auto it = pending.begin(); it != end; ++it) {
    out.insert(out.end(), it->second.begin(), it->second.end());
  }
  pending.erase(pending.begin(), end);
  std::sort(out.begin(), out.end(), by_tick_then_sender);
  return out;
}

}  // namespace

std::uint64_t channel_hash(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c,
                           std::uint64_t stream) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ a);
  h = splitmix64(h ^ b);
  h = splitmix64(h ^ c);
  return splitmix64(h ^ stream);
}

double channel_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t stream) {
  return static_cast<double>(channel_hash(seed, a, b, c, stream) >> 11) * 0x1.0p-53;
}

std::vector<int> hop_counts(const std::vector<core::Vec3>& r_o, std::size_t source, double d_com) {
  const std::size_t n = r_o.size();
  std::vector<int> hops(n, -1);
  if (source >= n || !finite(r_o[source])) return hops;
  // Nodes usable in the graph: finite positions only.
  std::vector<std::size_t> nodes;
  nodes.reserve(n);
  core::Vec3 lo = r_o[source], hi = r_o[source];
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(r_o[i])) continue;
    nodes.push_back(i);
    lo = lo.cwiseMin(r_o[i]);
    hi = hi.cwiseMax(r_o[i]);
  }
  // Fast path: every pair closer than d_com => all finite nodes one hop from the source.
  if ((hi - lo).norm() < d_com) {
    for (std::size_t i : nodes) hops[i] = (i == source) ? 0 : 1;
    return hops;
  }
  const double d2 = d_com * d_com;
  auto linked = [&](std::size_t i, std::size_t j) { return (r_o[i] - r_o[j]).squaredNorm() < d2; };
  std::deque<std::size_t> queue{source};
  hops[source] = 0;
  if (nodes.size() <= 64) {
    while (!queue.empty()) {
      std::size_t i = queue.front();
      queue.pop_front();
      for (std::size_t j : nodes) {
        if (hops[j] < 0 && linked(i, j)) {
          hops[j] = hops[i] + 1;
          queue.push_back(j);
        }
      }
    }
    return hops;
  }
  // Uniform grid of cell d_com: neighbours of a node lie in the 27 surrounding cells.
  auto cell = [&](const core::Vec3& r) {
    return Eigen::Vector3i(static_cast<int>(std::floor((r.x() - lo.x()) / d_com)),
                           static_cast<int>(std::floor((r.y() - lo.y()) / d_com)),
                           static_cast<int>(std::floor((r.z() - lo.z()) / d_com)));
  };
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x())) << 42) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y())) << 21) ^
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z()));
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t i : nodes) grid[key(cell(r_o[i]))].push_back(i);
  while (!queue.empty()) {
    std::size_t i = queue.front();
    queue.pop_front();
    const Eigen::Vector3i c = cell(r_o[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (hops[j] < 0 && linked(i, j)) {
              hops[j] = hops[i] + 1;
              queue.push_back(j);
            }
          }
        }
  }
  return hops;
}

// ---------------------------------------------------------------------------------------------
LinkLoss::LinkLoss(double p, double burst_length, std::uint64_t seed, core::AgentId receiver, core::AgentId sender)
    : p_(p),
      stay_bad_(burst_length > 1.0 ? 1.0 - 1.0 / burst_length : 0.0),
      to_bad_(burst_length > 1.0 && p < 1.0 ? p / (burst_length * (1.0 - p)) : p),
      independent_(!(burst_length > 1.0)),
      seed_(seed),
      receiver_(receiver),
      sender_(sender) {}

bool LinkLoss::step(bool bad_prev, std::uint64_t s) const {
  const double u = channel_uniform(seed_, receiver_, sender_, s, kStreamLoss);
  return u < (bad_prev ? stay_bad_ : to_bad_);
}

bool LinkLoss::lost(std::uint64_t s) {
  if (p_ <= 0.0) return false;
  if (p_ >= 1.0) return true;
  if (independent_) return channel_uniform(seed_, receiver_, sender_, s, kStreamLoss) < p_;
  // Gilbert chain: walk forward from the cached tick, or from s = 0.
  std::uint64_t t;
  bool state;
  if (cached_ && cache_s_ <= s) {
    t = cache_s_;
    state = cache_bad_;
  } else {
    t = 0;
    state = channel_uniform(seed_, receiver_, sender_, 0, kStreamLoss) < p_;  // stationary start
  }
  while (t < s) {
    ++t;
    state = step(state, t);
  }
  cached_ = true;
  cache_s_ = s;
  cache_bad_ = state;
  return state;
}

void validate(const core::ChannelParams& p, double Ts) {
  if (!(std::isfinite(Ts) && Ts > 0.0)) bad("Ts", Ts, "must be finite and > 0 s");
  if (!(std::isfinite(p.tau_com) && p.tau_com >= 0.0)) bad("tau_com", p.tau_com, "must be finite and >= 0 s");
  if (!(std::isfinite(p.jitter) && p.jitter >= 0.0)) bad("jitter", p.jitter, "must be finite and >= 0 s");
  if (!(std::isfinite(p.d_com) && p.d_com > 0.0)) bad("d_com", p.d_com, "must be finite and > 0 m");
  if (!(p.loss >= 0.0 && p.loss <= 1.0)) bad("loss", p.loss, "must be in [0, 1]");
  if (!(std::isfinite(p.burst_length) && p.burst_length >= 1.0))
    bad("burst_length", p.burst_length, "must be finite and >= 1");
  if (p.burst_length > 1.0 && p.loss > 0.0 && p.loss < 1.0 && p.burst_length < p.loss / (1.0 - p.loss)) {
    bad("burst_length", p.burst_length,
        "must be >= loss / (1 - loss) = " + std::to_string(p.loss / (1.0 - p.loss)) + " (Gilbert chain)");
  }
}

// The loss chain of the link sender -> self, created on first use (seeded by the link, so that it
// does not depend on when the first message arrived). Shared by both channels.
static LinkLoss& link_state(std::map<core::AgentId, LinkLoss>& links, const core::ChannelParams& p, std::uint64_t seed,
                            core::AgentId self, core::AgentId sender) {
  auto it = links.find(sender);
  if (it == links.end()) it = links.emplace(sender, LinkLoss(p.loss, p.burst_length, seed, self, sender)).first;
  return it->second;
}

// ---------------------------------------------------------------------------------------------
ReceiverChannel::ReceiverChannel(core::AgentId self, const core::ChannelParams& p, double Ts, std::uint64_t seed)
    : self_(self), p_(p), Ts_(Ts), seed_(seed) {
  validate(p, Ts);
}

LinkLoss& ReceiverChannel::link(core::AgentId sender) { return link_state(links_, p_, seed_, self_, sender); }

void ReceiverChannel::push(const core::SwarmEntry& raw) {
  if (raw.agent_id == self_) return;
  if (raw.seq < forgotten_before_) {
    ++stats_.too_late;
    return;
  }
  TickData& td = ticks_[raw.seq];
  if (!td.raw.emplace(raw.agent_id, raw).second) {
    ++stats_.duplicate;
    return;
  }
  ++stats_.pushed;
  if (raw.seq >= evaluated_before_) return;
  // Late: its tick's graph was already used; place it in that graph (with its own position).
  ++stats_.late;
  core::Vec3 own;
  if (!own_at(raw.seq, own)) {
    ++stats_.no_own;
    return;
  }
  const std::vector<int> hops = hops_of_tick(raw.seq, td, own);
  const auto idx = static_cast<std::size_t>(std::distance(td.raw.begin(), td.raw.find(raw.agent_id)));
  schedule(raw.seq, raw, hops[idx + 1]);
}

void ReceiverChannel::set_own(std::uint64_t tick, const core::Vec3& r_o) { own_[tick] = r_o; }

bool ReceiverChannel::own_at(std::uint64_t s, core::Vec3& r_o) const {
  auto it = own_.upper_bound(s);
  if (it == own_.begin()) return false;
  r_o = std::prev(it)->second;
  return true;
}

// Node 0 is the receiver, node 1 + i the i-th sender of tick s in id order.
std::vector<int> ReceiverChannel::hops_of_tick(std::uint64_t, const TickData& td, const core::Vec3& own) const {
  std::vector<core::Vec3> r_o;
  r_o.reserve(td.raw.size() + 1);
  r_o.push_back(own);
  for (const auto& [id, e] : td.raw) r_o.push_back(e.r_o);
  return hop_counts(r_o, 0, p_.d_com);
}

std::uint64_t ReceiverChannel::delay_ticks(core::AgentId sender, std::uint64_t s, int hops) const {
  double tau = hops * p_.tau_com;  // (4.2): tau_ij = dist(i, j) * tau_com
  if (p_.jitter > 0.0) {
    // Box-Muller from two hashed uniforms; 1 - u1 in (0, 1] keeps the log finite.
    const double u1 = channel_uniform(seed_, self_, sender, s, kStreamJitter1);
    const double u2 = channel_uniform(seed_, self_, sender, s, kStreamJitter2);
    const double z = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
    tau = std::max(0.0, tau + p_.jitter * z);
  }
  const double ticks = std::ceil(tau / Ts_ - 1e-9);
  return ticks < 1.0 ? 1u : static_cast<std::uint64_t>(ticks);
}

bool Partition::cuts(core::AgentId a, core::AgentId b, std::uint64_t s) const {
  if (s < from || s >= to) return false;
  const bool in_a = std::find(group.begin(), group.end(), a) != group.end();
  const bool in_b = std::find(group.begin(), group.end(), b) != group.end();
  return in_a != in_b;
}

void ReceiverChannel::schedule(std::uint64_t s, const core::SwarmEntry& e, int hops) {
  if (hops < 0) {
    ++stats_.unreachable;
    return;
  }
  if (link(e.agent_id).lost(s)) {
    ++stats_.lost;
    return;
  }
  for (const Partition& p : partitions_)
    if (p.cuts(self_, e.agent_id, s)) {
      ++stats_.partitioned;
      return;
    }
  pending_[s + delay_ticks(e.agent_id, s, hops)].push_back(e);
}

void ReceiverChannel::evaluate(std::uint64_t s, TickData& td) {
  core::Vec3 own;
  if (!own_at(s, own)) {
    stats_.no_own += td.raw.size();
    return;
  }
  const std::vector<int> hops = hops_of_tick(s, td, own);
  std::size_t i = 1;
  for (const auto& [id, e] : td.raw) schedule(s, e, hops[i++]);
}

std::vector<core::SwarmEntry> ReceiverChannel::deliver(std::uint64_t k) {
  // Every tick s < k may deliver at k (one tick minimum): evaluate its graph now, in tick order.
  for (auto it = ticks_.lower_bound(evaluated_before_); it != ticks_.end() && it->first < k; ++it) {
    evaluate(it->first, it->second);
  }
  evaluated_before_ = std::max(evaluated_before_, k);
  std::vector<core::SwarmEntry> out = take_due(pending_, k);
  stats_.delivered += out.size();
  prune(k);
  return out;
}

void ReceiverChannel::prune(std::uint64_t k) {
  if (k <= kKeepTicks) return;
  const std::uint64_t horizon = k - kKeepTicks;
  ticks_.erase(ticks_.begin(), ticks_.lower_bound(horizon));
  // Keep the latest own position before the horizon: own_at() falls back on it.
  auto it = own_.lower_bound(horizon);
  if (it != own_.begin()) own_.erase(own_.begin(), std::prev(it));
  forgotten_before_ = std::max(forgotten_before_, horizon);
}

// ---------------------------------------------------------------------------------------------
SensedChannel::SensedChannel(core::AgentId self, const core::ChannelParams& p, double Ts, std::uint64_t seed)
    : self_(self), p_(p), seed_(seed) {
  validate(p, Ts);
}

LinkLoss& SensedChannel::link(core::AgentId sender) { return link_state(links_, p_, seed_, self_, sender); }

void SensedChannel::push(const core::SwarmEntry& raw) {
  if (raw.agent_id == self_) return;
  if (raw.seq < forgotten_before_) {
    ++stats_.too_late;
    return;
  }
  TickData& td = ticks_[raw.seq];
  if (!td.raw.emplace(raw.agent_id, raw).second) {
    ++stats_.duplicate;
    return;
  }
  ++stats_.pushed;
  if (raw.seq < evaluated_before_) {
    ++stats_.late;
    consider(raw.seq, raw);
  }
}

void SensedChannel::set_sensed(std::uint64_t tick, std::vector<core::AgentId> ids) {
  std::sort(ids.begin(), ids.end());
  sensed_[tick] = std::move(ids);
}

void SensedChannel::consider(std::uint64_t s, const core::SwarmEntry& e) {
  auto it = sensed_.find(s);
  if (it == sensed_.end()) {
    ++stats_.no_own;
    return;
  }
  // (5.2.1) one hop, to sensed agents only.
  if (!std::binary_search(it->second.begin(), it->second.end(), e.agent_id)) {
    ++stats_.unreachable;
    return;
  }
  if (link(e.agent_id).lost(s)) {
    ++stats_.lost;
    return;
  }
  pending_[s + 1].push_back(e);
}

std::vector<core::SwarmEntry> SensedChannel::deliver(std::uint64_t k) {
  for (auto it = ticks_.lower_bound(evaluated_before_); it != ticks_.end() && it->first < k; ++it) {
    for (const auto& [id, e] : it->second.raw) consider(it->first, e);
  }
  evaluated_before_ = std::max(evaluated_before_, k);
  std::vector<core::SwarmEntry> out = take_due(pending_, k);
  stats_.delivered += out.size();
  prune(k);
  return out;
}

void SensedChannel::prune(std::uint64_t k) {
  if (k <= kKeepTicks) return;
  const std::uint64_t horizon = k - kKeepTicks;
  ticks_.erase(ticks_.begin(), ticks_.lower_bound(horizon));
  sensed_.erase(sensed_.begin(), sensed_.lower_bound(horizon));
  forgotten_before_ = std::max(forgotten_before_, horizon);
}

}  // namespace swarmnav::transport
