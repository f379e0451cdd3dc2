#include "swarmnav/node/indoor_node.hpp"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace swarmnav::node {
namespace {

const IndoorNodeConfig& checked(const IndoorNodeConfig& c) {
  if (c.swarm_size < 2)
    throw std::invalid_argument("IndoorNodeConfig.swarm_size = " + std::to_string(c.swarm_size) + ": must be >= 2");
  return c;
}

void append_double(std::string& s, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  s += buf;
}

bool parse_double(const char*& p, double& v) {
  char* end = nullptr;
  errno = 0;
  v = std::strtod(p, &end);
  if (end == p || errno == ERANGE) return false;
  p = end;
  return true;
}

bool parse_u64(const char*& p, std::uint64_t& v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(p, &end, 10);
  if (end == p || errno == ERANGE) return false;
  v = x;
  p = end;
  return true;
}

bool expect(const char*& p, const char* lit) {
  for (; *lit; ++lit, ++p)
    if (*p != *lit) return false;
  return true;
}

}  // namespace

std::string encode_indoor_report(const IndoorReport& r) {
  std::string s = "id=" + std::to_string(r.id) + " k=" + std::to_string(r.tick) + " rank=" + std::to_string(r.rank) +
                  " wp=" + std::to_string(r.waypoint) + " lead=" + (r.led ? "1" : "0") + (r.leads ? "1" : "0") +
                  (r.took_lead ? "1" : "0") + (r.stepped_back ? "1" : "0") + " tgt=";
  if (r.has_target) {
    append_double(s, r.target_rel.x());
    s += ',';
    append_double(s, r.target_rel.y());
  } else {
    s += "none";
  }
  s += " sigma=";
  for (std::size_t k = 0; k < r.sigma.size(); ++k) {
    if (k) s += ',';
    s += std::to_string(r.sigma[k]);
  }
  return s;
}

bool decode_indoor_report(const std::string& text, IndoorReport& r) {
  const char* p = text.c_str();
  std::uint64_t v = 0;
  if (!expect(p, "id=") || !parse_u64(p, v)) return false;
  r.id = static_cast<core::AgentId>(v);
  if (!expect(p, " k=") || !parse_u64(p, r.tick)) return false;
  if (!expect(p, " rank=")) return false;
  char* end = nullptr;
  const long rank = std::strtol(p, &end, 10);
  if (end == p) return false;
  r.rank = static_cast<std::int32_t>(rank);
  p = end;
  if (!expect(p, " wp=") || !parse_u64(p, r.waypoint)) return false;
  if (!expect(p, " lead=")) return false;
  bool* flags[] = {&r.led, &r.leads, &r.took_lead, &r.stepped_back};
  for (bool* f : flags) {
    if (*p != '0' && *p != '1') return false;
    *f = *p++ == '1';
  }
  if (!expect(p, " tgt=")) return false;
  if (std::strncmp(p, "none", 4) == 0) {
    r.has_target = false;
    r.target_rel = core::Vec2::Zero();
    p += 4;
  } else {
    double x = 0.0, y = 0.0;
    if (!parse_double(p, x) || !expect(p, ",") || !parse_double(p, y)) return false;
    r.has_target = true;
    r.target_rel = core::Vec2(x, y);
  }
  if (!expect(p, " sigma=")) return false;
  r.sigma.clear();
  while (*p) {
    if (!parse_u64(p, v)) return false;
    r.sigma.push_back(static_cast<core::AgentId>(v));
    if (*p == ',') ++p;
    else if (*p) return false;
  }
  return true;
}

IndoorNode::IndoorNode(const IndoorNodeConfig& config, transport::Bus& bus)
    : cfg_(checked(config)),
      bus_(bus),
      channel_(config.id, config.channel, config.params.Ts, config.seed),
      // (5.26) initial estimates: N - 1 for followers, 0 for the leader (5.23).
      rank_(config.id == config.leader ? 0 : static_cast<std::int32_t>(config.swarm_size) - 1) {
  agent_ = std::make_unique<agent::IndoorAgent>(cfg_.params, cfg_.swarm_size, cfg_.id, cfg_.id == cfg_.leader,
                                                 cfg_.path_o);
}

int IndoorNode::poll() {
  ticks_buf_.clear();
  states_buf_.clear();
  perc_buf_.clear();
  entries_buf_.clear();
  bus_.take_ticks(ticks_buf_);
  bus_.take_states(states_buf_);
  bus_.take_perceptions(perc_buf_);
  bus_.take_entries(entries_buf_);
  if (!alive_) return 0;
  entries_received_ += entries_buf_.size();
  for (const auto& e : entries_buf_) {
    senders_[e.agent_id] = true;
    channel_.push(e);
  }
  for (const auto& s : states_buf_)
    if (s.id == id()) states_[s.tick] = s;
  for (auto& p : perc_buf_)
    if (p.id == id()) perceptions_[p.tick] = std::move(p);
  for (auto& tk : ticks_buf_) pending_ticks_.push_back(std::move(tk));

  const std::int32_t initial_rank = static_cast<std::int32_t>(cfg_.swarm_size) - 1;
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
    auto st = states_.find(tick.k);
    auto pc = perceptions_.find(tick.k);
    if (st == states_.end() || pc == perceptions_.end()) break;  // inputs of this tick not there yet
    const core::Perception& perc = pc->second;

    // Neighbours' ranks of (5.26), aligned with perc.agents.
    ranks_.assign(perc.agents.size(), agent::kRankUnknown);
    // Sigma agreement: whether a sensed agent's broadcast of k - 1 listed me among the edges its own rules kept.
    const bool agree = cfg_.params.sigma_agreement == agent::SigmaAgreement::Either;
    peer_kept_.assign(agree ? perc.agents.size() : 0, 0);
    // Their claims to the lead (failover elect), aligned with perc.agents; none when not heard.
    const bool elect = cfg_.params.failover == agent::Failover::Elect;
    claims_.assign(elect ? perc.agents.size() : 0, agent::IndoorClaim{});
    if (tick.k == 0) {
      for (std::size_t a = 0; a < perc.agents.size(); ++a) {
        ranks_[a] = perc.agents[a].id == cfg_.leader ? 0 : initial_rank;
        if (elect)
          claims_[a] =
              agent::IndoorAgent::initial_claim(cfg_.params, perc.agents[a].id, perc.agents[a].id == cfg_.leader);
      }
    } else {
      sensed_.clear();
      for (const auto& a : perc.agents) sensed_.push_back(a.id);
      channel_.set_sensed(tick.k - 1, sensed_);
      for (const auto& e : channel_.deliver(tick.k)) {
        if (e.seq + 1 != tick.k) continue;  // only the previous tick's broadcast is the neighbour's rank
        for (std::size_t a = 0; a < perc.agents.size(); ++a) {
          if (perc.agents[a].id != e.agent_id) continue;
          ranks_[a] = e.rank;
          if (agree) peer_kept_[a] = std::binary_search(e.sigma_kept.begin(), e.sigma_kept.end(), id());
          if (elect && e.claim_id != 0) claims_[a] = {e.claim_key, e.claim_id, e.claim_hops, e.waypoint};
        }
      }
    }

    const agent::PeerKeptFlags peer(peer_kept_);
    // Its own position: read by the agent only while it leads or when it takes the lead (a follower
    // does not know it, 5.2.4).
    const core::Vec2 r_o(st->second.r_o.x(), st->second.r_o.y());
    const bool led = agent_->leading();
    const agent::IndoorStep out = agent_->step(perc, ranks_, claims_, r_o, &peer);
    rank_ = out.rank;
    const agent::IndoorClaim& claim = agent_->claim();

    core::SwarmEntry e;
    e.agent_id = id();
    e.swarm_id = cfg_.swarm_id;
    e.stamp = tick.t;
    e.seq = tick.k;
    e.state = agent_->leading() ? core::TaskState::Lead : core::TaskState::Flow;
    e.v_o = core::Vec3(out.u.x(), out.u.y(), 0.0) / cfg_.params.Ts;
    e.u_o = core::Vec3(out.u.x(), out.u.y(), 0.0);
    e.rank = out.rank;
    e.sigma_kept = agent_->own_kept();
    if (!claim.none()) {
      e.claim_key = claim.key;
      e.claim_id = claim.id;
      e.claim_hops = claim.hops;
      e.waypoint = claim.waypoint;
    }
    bus_.publish_entry(e);

    IndoorReport rep;
    rep.id = id();
    rep.tick = tick.k;
    rep.rank = out.rank;
    rep.has_target = out.has_target;
    rep.target_rel = out.target_rel;
    rep.waypoint = agent_->waypoint_index();
    rep.sigma = agent_->sigma_neighbours();
    rep.led = led;
    rep.leads = agent_->leading();
    rep.took_lead = agent_->took_lead();
    rep.stepped_back = agent_->stepped_back();
    bus_.publish_event({tick.t, id(), kIndoorReportKind, encode_indoor_report(rep)});

    core::Command c;
    c.id = id();
    c.tick = tick.k;
    c.u_o = core::Vec3(out.u.x(), out.u.y(), 0.0);
    c.state = e.state;
    c.finished = false;  // indoors the sim decides the end (success criterion from the true state)
    bus_.publish_command(c);

    have_last_tick_ = true;
    last_tick_ = tick.k;
    states_.erase(states_.begin(), states_.upper_bound(tick.k));
    perceptions_.erase(perceptions_.begin(), perceptions_.upper_bound(tick.k));
    pending_ticks_.pop_front();
    ++stepped;
    ++stepped_total_;
  }
  return stepped;
}

}  // namespace swarmnav::node
