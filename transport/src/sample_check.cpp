#include "swarmnav/transport/sample_check.hpp"

#include <algorithm>
#include <cmath>

namespace swarmnav::transport {

namespace {

using R = std::optional<RejectCause>;

bool finite(const core::Vec3& v) { return v.allFinite(); }
bool finite(const core::Vec2& v) { return v.allFinite(); }
bool within(const core::Vec3& v, double bound) { return v.cwiseAbs().maxCoeff() <= bound; }

// Strictly increasing: sorted and without duplicates.
template <class It, class Key>
bool increasing(It b, It e, Key key) {
  for (It i = b; i != e && std::next(i) != e; ++i)
    if (!(key(*i) < key(*std::next(i)))) return false;
  return true;
}

// An event kind is a short machine-readable word: [a-z0-9_], 1 to 32 characters.
bool is_kind(const std::string& k) {
  if (k.empty() || k.size() > 32) return false;
  return std::all_of(k.begin(), k.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

const char* to_string(RejectCause c) {
  switch (c) {
    case RejectCause::NonFinite:
      return "non_finite";
    case RejectCause::Position:
      return "position";
    case RejectCause::Velocity:
      return "velocity";
    case RejectCause::Input:
      return "input";
    case RejectCause::UnknownAgent:
      return "unknown_agent";
    case RejectCause::UnknownSwarm:
      return "unknown_swarm";
    case RejectCause::Malformed:
      return "malformed";
    case RejectCause::TickWindow:
      return "tick_window";
    case RejectCause::Backwards:
      return "backwards";
    case RejectCause::FutureStamp:
      return "future_stamp";
    case RejectCause::StaleStamp:
      return "stale_stamp";
    case RejectCause::UnboundWriter:
      return "unbound_writer";
    case RejectCause::WrongWriter:
      return "wrong_writer";
  }
  return "?";
}

std::optional<RejectCause> identity_check(Sender from, Sender as) {
  switch (from.kind) {
    case Sender::Kind::Any:
      return std::nullopt;
    case Sender::Kind::Unbound:
      return RejectCause::UnboundWriter;
    case Sender::Kind::Sim:
    case Sender::Kind::Agent:
      if (from.kind == as.kind && (from.kind == Sender::Kind::Sim || from.id == as.id)) return std::nullopt;
      return RejectCause::WrongWriter;
  }
  return RejectCause::UnboundWriter;
}

SampleValidator::SampleValidator(SampleLimits limits, core::AgentId self) : limits_(std::move(limits)), self_(self) {
  std::sort(limits_.agents.begin(), limits_.agents.end());
}

void SampleValidator::own_tick(std::uint64_t k) {
  if (!have_ref_ || k > ref_) ref_ = k;
  have_ref_ = true;
}

std::optional<std::uint64_t> SampleValidator::reference() const {
  return have_ref_ ? std::optional<std::uint64_t>(ref_) : std::nullopt;
}

bool SampleValidator::known(core::AgentId id) const {
  return limits_.agents.empty() || std::binary_search(limits_.agents.begin(), limits_.agents.end(), id);
}

R SampleValidator::position(const core::Vec3& r) const {
  if ((r.array() < limits_.box_min.array()).any() || (r.array() > limits_.box_max.array()).any())
    return RejectCause::Position;
  return std::nullopt;
}

// k beyond the run's last tick, or (once the receiver has a clock) outside [K − window, K + window].
R SampleValidator::in_window(std::uint64_t k) const {
  if (k > limits_.last_tick) return RejectCause::TickWindow;
  if (!have_ref_) return std::nullopt;
  const std::uint64_t w = limits_.window;
  const std::uint64_t lo = ref_ > w ? ref_ - w : 0;
  const std::uint64_t hi = ref_ > ~std::uint64_t{0} - w ? ~std::uint64_t{0} : ref_ + w;
  if (k < lo || k > hi) return RejectCause::TickWindow;
  return std::nullopt;
}

// A stamp t (s, sim clock): never before 0; once the receiver has a clock, not after
// (K + window + 1/2)·Ts and, if check_age, not before K·Ts − max_age.
R SampleValidator::stamp(double t, bool check_age) const {
  if (t < 0.0) return RejectCause::StaleStamp;
  if (t > (static_cast<double>(limits_.last_tick) + 0.5) * limits_.Ts) return RejectCause::FutureStamp;
  if (!have_ref_) return std::nullopt;
  const double now = static_cast<double>(ref_) * limits_.Ts;
  if (t > now + (static_cast<double>(limits_.window) + 0.5) * limits_.Ts) return RejectCause::FutureStamp;
  if (check_age && t < now - limits_.max_age) return RejectCause::StaleStamp;
  return std::nullopt;
}

R SampleValidator::entry_content(const core::SwarmEntry& e) const {
  if (!std::isfinite(e.stamp) || !finite(e.r_o) || !finite(e.v_o) || !finite(e.u_o)) return RejectCause::NonFinite;
  if (auto r = position(e.r_o)) return r;
  if (!within(e.v_o, limits_.v_max)) return RejectCause::Velocity;
  if (!within(e.u_o, limits_.u_max)) return RejectCause::Input;
  if (!known(e.agent_id)) return RejectCause::UnknownAgent;
  if (limits_.swarm_id != 0 && e.swarm_id != limits_.swarm_id) return RejectCause::UnknownSwarm;
  if (!increasing(e.sigma_kept.begin(), e.sigma_kept.end(), [](core::AgentId i) { return i; }))
    return RejectCause::Malformed;
  for (core::AgentId j : e.sigma_kept)
    if (!known(j)) return RejectCause::UnknownAgent;
  // A claim to the lead (indoor failover): none (claimant 0, key and hops 0), or a known claimant,
  // key >= 0, hops below N (a relayed claim dies at N hops, agent::IndoorAgent).
  if (e.claim_id == 0) {
    if (e.claim_key != 0 || e.claim_hops != 0) return RejectCause::Malformed;
  } else {
    if (!known(e.claim_id)) return RejectCause::UnknownAgent;
    if (e.claim_key < 0 || e.claim_hops < 0 ||
        (!limits_.agents.empty() && static_cast<std::size_t>(e.claim_hops) >= limits_.agents.size()))
      return RejectCause::Malformed;
  }
  return std::nullopt;
}

R SampleValidator::entry(const core::SwarmEntry& e, Sender from) {
  if (auto r = entry_content(e)) return r;
  if (auto r = in_window(e.seq)) return r;
  constexpr std::uint64_t kSpan = 64;  // seqs the window remembers (bits of SeqWindow::seen)
  auto last = entries_seen_.find(e.agent_id);
  if (last != entries_seen_.end() && e.seq <= last->second.newest) {
    const std::uint64_t behind = last->second.newest - e.seq;
    if (behind >= kSpan || (last->second.seen >> behind & 1u)) return RejectCause::Backwards;
  }
  if (auto r = stamp(e.stamp, true)) return r;
  if (auto r = identity_check(from, Sender::agent(e.agent_id))) return r;
  if (last == entries_seen_.end()) {
    entries_seen_[e.agent_id] = {e.seq, 1u};
  } else if (SeqWindow& w = last->second; e.seq > w.newest) {
    const std::uint64_t ahead = e.seq - w.newest;
    w.seen = ahead >= kSpan ? 1u : (w.seen << ahead) | 1u;
    w.newest = e.seq;
  } else {
    w.seen |= std::uint64_t{1} << (w.newest - e.seq);
  }
  return std::nullopt;
}

R SampleValidator::state(const core::AgentState& s, Sender from) {
  if (!std::isfinite(s.t) || !finite(s.r_o) || !finite(s.v_o)) return RejectCause::NonFinite;
  if (auto r = position(s.r_o)) return r;
  if (!within(s.v_o, limits_.v_max)) return RejectCause::Velocity;
  if (s.id != self_ || !known(s.id)) return RejectCause::UnknownAgent;
  // The own state is stamped with the sim's clock like a tick, and may likewise jump ahead: an agent
  // frozen for a while (a pause fault's SIGSTOP) gets the state of the current tick before that
  // tick, since topics are not ordered among themselves; a window would refuse it for good.
  if (s.tick > limits_.last_tick) return RejectCause::TickWindow;
  if (last_state_ && s.tick <= *last_state_) return RejectCause::Backwards;
  // A state's stamp is its tick's: k·Ts (half a period either way for the rounding of k·Ts).
  const double tk = static_cast<double>(s.tick) * limits_.Ts;
  if (s.t > tk + 0.5 * limits_.Ts) return RejectCause::FutureStamp;
  if (s.t < tk - 0.5 * limits_.Ts) return RejectCause::StaleStamp;
  if (auto r = identity_check(from, Sender::sim())) return r;
  last_state_ = s.tick;
  own_tick(s.tick);
  return std::nullopt;
}

R SampleValidator::perception(const core::Perception& p, Sender from) {
  if (!finite(p.obstacle_rel)) return RejectCause::NonFinite;
  for (const auto& a : p.agents)
    if (!finite(a.r_rel) || !std::isfinite(a.down_rel)) return RejectCause::NonFinite;
  if (p.obstacle_rel.cwiseAbs().maxCoeff() > limits_.rel_max) return RejectCause::Position;
  for (const auto& a : p.agents)
    if (a.r_rel.cwiseAbs().maxCoeff() > limits_.rel_max || std::abs(a.down_rel) > limits_.rel_max)
      return RejectCause::Position;
  if (p.id != self_ || !known(p.id)) return RejectCause::UnknownAgent;
  for (const auto& a : p.agents)
    if (!known(a.id) || a.id == self_) return RejectCause::UnknownAgent;
  if (!increasing(p.agents.begin(), p.agents.end(), [](const core::SensedAgent& a) { return a.id; }))
    return RejectCause::Malformed;
  if (auto r = in_window(p.tick)) return r;
  if (last_perception_ && p.tick <= *last_perception_) return RejectCause::Backwards;
  if (auto r = identity_check(from, Sender::sim())) return r;
  last_perception_ = p.tick;
  return std::nullopt;
}

R SampleValidator::tick(const core::Tick& t, Sender from) {
  if (!std::isfinite(t.t)) return RejectCause::NonFinite;
  for (core::AgentId id : t.alive)
    if (!known(id)) return RejectCause::UnknownAgent;
  if (!increasing(t.alive.begin(), t.alive.end(), [](core::AgentId i) { return i; })) return RejectCause::Malformed;
  if (t.k > limits_.last_tick) return RejectCause::TickWindow;
  // The sim's clock itself: never backwards, but it may jump ahead (an agent that joined late; real
  // time, where KEEP_LAST drops the ticks an agent starved of CPU did not take). A window here would
  // lock such an agent out for good; the other samples' windows follow the ticks accepted.
  if (last_tick_ && t.k <= *last_tick_) return RejectCause::Backwards;
  const double tk = static_cast<double>(t.k) * limits_.Ts;
  if (t.t > tk + 0.5 * limits_.Ts) return RejectCause::FutureStamp;
  if (t.t < tk - 0.5 * limits_.Ts) return RejectCause::StaleStamp;
  if (auto r = identity_check(from, Sender::sim())) return r;
  last_tick_ = t.k;
  own_tick(t.k);
  return std::nullopt;
}

R SampleValidator::command(const core::Command& c, Sender from) {
  if (!finite(c.u_o)) return RejectCause::NonFinite;
  if (!within(c.u_o, limits_.u_max)) return RejectCause::Input;
  if (!known(c.id)) return RejectCause::UnknownAgent;
  if (static_cast<std::uint8_t>(c.state) > static_cast<std::uint8_t>(core::TaskState::Stop))
    return RejectCause::Malformed;
  if (auto r = in_window(c.tick)) return r;
  auto last = last_command_.find(c.id);
  if (last != last_command_.end() && c.tick <= last->second) return RejectCause::Backwards;
  if (auto r = identity_check(from, Sender::agent(c.id))) return r;
  last_command_[c.id] = c.tick;
  return std::nullopt;
}

R SampleValidator::event(const core::RunEvent& e, Sender from) {
  if (!std::isfinite(e.t)) return RejectCause::NonFinite;
  if (!known(e.id)) return RejectCause::UnknownAgent;
  if (!is_kind(e.kind) || e.detail.size() > limits_.max_detail) return RejectCause::Malformed;
  // Events are records, not inputs of a step: a genuine one may arrive long after its tick (a
  // reliable repair every 0.5 s of wall time is hundreds of lockstep ticks), so only the future counts.
  if (auto r = stamp(e.t, false)) return r;
  if (auto r = identity_check(from, Sender::agent(e.id))) return r;
  return std::nullopt;
}

bool RejectCounter::add(RejectCause c, double now_s, std::uint64_t* unlogged) {
  const auto i = static_cast<std::size_t>(c);
  std::lock_guard<std::mutex> lock(mu_);
  ++counts_[i];
  if (counts_[i] <= kBurst || now_s - last_log_[i] >= kPeriod) {
    last_log_[i] = now_s;
    if (unlogged) *unlogged = unlogged_[i];
    unlogged_[i] = 0;
    return true;
  }
  ++unlogged_[i];
  return false;
}

RejectCounter::Counts RejectCounter::counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counts_;
}

std::uint64_t RejectCounter::total() const {
  std::uint64_t n = 0;
  for (auto c : counts()) n += c;
  return n;
}

}  // namespace swarmnav::transport
