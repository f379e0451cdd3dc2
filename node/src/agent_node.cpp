#include "swarmnav/node/agent_node.hpp"

#include <algorithm>

namespace swarmnav::node {

AgentNode::AgentNode(const AgentNodeConfig& config, transport::Bus& bus)
    : bus_(bus),
      agent_(config.agent),
      channel_(config.agent.id, config.channel, config.agent.params.Ts, config.seed),
      sensing_(config.agent.params.proximity_range > 0.0) {
  for (const auto& p : config.partitions) channel_.add_partition(p);
  for (const auto& p : config.pauses)
    if (p.agent == config.agent.id) pauses_.push_back(p);
}

bool AgentNode::paused(std::uint64_t k) const {
  return std::any_of(pauses_.begin(), pauses_.end(), [k](const transport::Pause& p) { return p.covers(k); });
}

int AgentNode::poll() {
  ticks_buf_.clear();
  states_buf_.clear();
  entries_buf_.clear();
  bus_.take_ticks(ticks_buf_);
  bus_.take_states(states_buf_);
  bus_.take_entries(entries_buf_);
  take_perceptions();
  if (!alive_) return 0;
  // A pause (fault): what was sent while this agent was frozen never reaches it, whenever the bus
  // hands it over (an entry's seq is its send tick).
  for (const auto& e : entries_buf_)
    if (!paused(e.seq)) channel_.push(e);
  for (const auto& s : states_buf_)
    if (s.id == id()) states_[s.tick] = s;
  for (auto& tk : ticks_buf_) pending_ticks_.push_back(std::move(tk));

  int stepped = 0;
  while (!pending_ticks_.empty()) {
    const core::Tick& tick = pending_ticks_.front();
    if (have_last_tick_ && tick.k <= last_tick_) {  // duplicate or stale tick
      pending_ticks_.pop_front();
      continue;
    }
    if (!std::binary_search(tick.alive.begin(), tick.alive.end(), id())) {
      alive_ = false;  // killed by the sim: never answers again
      pending_ticks_.clear();
      break;
    }
    // Frozen (pause fault): no step, nothing sent, and no state needed (after a SIGSTOP over DDS the
    // states of the pause may be gone: a frozen reader's queue overflows).
    if (paused(tick.k)) {
      have_last_tick_ = true;
      last_tick_ = tick.k;
      states_.erase(states_.begin(), states_.upper_bound(tick.k));
      sensed_.erase(sensed_.begin(), sensed_.upper_bound(tick.k));
      pending_ticks_.pop_front();
      continue;
    }
    auto st = states_.find(tick.k);
    if (st == states_.end()) break;  // own state of this tick not there yet
    auto pc = sensed_.find(tick.k);
    if (sensing_ && pc == sensed_.end()) break;  // own perception of this tick not there yet
    const core::AgentState own = st->second;
    channel_.set_own(tick.k, own.r_o);
    const std::vector<core::SwarmEntry> delivered = channel_.deliver(tick.k);
    last_ = sensing_ ? agent_.step(own, delivered, pc->second, tick.t) : agent_.step(own, delivered, tick.t);

    bus_.publish_entry(last_.entry);
    for (const auto& ev : last_.events) bus_.publish_event({tick.t, id(), ev.kind, ev.detail});
    core::Command c;
    c.id = id();
    c.tick = tick.k;
    c.u_o = last_.u_o;
    c.state = last_.state;
    c.finished = last_.finished;
    bus_.publish_command(c);

    have_last_tick_ = true;
    last_tick_ = tick.k;
    states_.erase(states_.begin(), states_.upper_bound(tick.k));
    sensed_.erase(sensed_.begin(), sensed_.upper_bound(tick.k));
    pending_ticks_.pop_front();
    ++stepped;
  }
  return stepped;
}

void AgentNode::take_perceptions() {
  perceptions_buf_.clear();
  bus_.take_perceptions(perceptions_buf_);
  if (!sensing_ || !alive_) return;
  for (auto& p : perceptions_buf_)
    if (p.id == id()) {
      if (p.tick >= newest_perception_) {
        newest_perception_ = p.tick;
        sensed_newest_ = p.agents;  // real time: the newest, held like the own state
      }
      sensed_[p.tick] = std::move(p.agents);
    }
}

void AgentNode::take_realtime_inputs() {
  ticks_buf_.clear();
  states_buf_.clear();
  entries_buf_.clear();
  bus_.take_ticks(ticks_buf_);
  bus_.take_states(states_buf_);
  bus_.take_entries(entries_buf_);
  take_perceptions();
  sensed_.clear();  // real time uses the newest only
  if (!alive_) return;
  for (const auto& e : entries_buf_) channel_.push(e);
  for (const auto& s : states_buf_) {
    if (s.id != id()) continue;
    if (!have_own_ || s.tick >= own_newest_.tick) own_newest_ = s;  // zero-order hold on the newest
    have_own_ = true;
  }
  // The newest tick's alive list decides: a tick without this agent means it was killed.
  const core::Tick* newest = nullptr;
  for (const auto& tk : ticks_buf_)
    if (!newest || tk.k > newest->k) newest = &tk;
  if (newest && (!have_last_tick_ || newest->k > last_tick_)) {
    have_last_tick_ = true;
    last_tick_ = newest->k;
    if (!std::binary_search(newest->alive.begin(), newest->alive.end(), id())) alive_ = false;
  }
}

bool AgentNode::has_own_state() {
  take_realtime_inputs();
  return alive_ && have_own_;
}

bool AgentNode::step_realtime(std::uint64_t k) {
  take_realtime_inputs();
  if (!alive_ || !have_own_) return false;
  // The own period counter is this agent's clock: own.tick is broadcast as entry.seq (send tick
  // of the channel model), t = k Ts is the clock of the entries' stamps.
  const double Ts = agent_.config().params.Ts;
  core::AgentState own = own_newest_;
  own.tick = k;
  own.t = static_cast<double>(k) * Ts;
  channel_.set_own(k, own.r_o);
  const std::vector<core::SwarmEntry> delivered = channel_.deliver(k);
  last_ = sensing_ ? agent_.step(own, delivered, sensed_newest_, own.t) : agent_.step(own, delivered, own.t);

  bus_.publish_entry(last_.entry);
  for (const auto& ev : last_.events) bus_.publish_event({own.t, id(), ev.kind, ev.detail});
  core::Command c;
  c.id = id();
  c.tick = k;
  c.u_o = last_.u_o;
  c.state = last_.state;
  c.finished = last_.finished;
  bus_.publish_command(c);
  return true;
}

}  // namespace swarmnav::node
