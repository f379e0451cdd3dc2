#pragma once
// Conversions between the plain messages (messages.hpp) and the fastddsgen types (idl/swarmnav.idl),
// field for field (Perception.heard is filled and read by DdsBus itself). Internal to transport/dds/.
#include "swarmnav/core/messages.hpp"
#include "swarmnav/idl/swarmnav.h"

#include <array>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmnav::transport::dds_detail {

inline std::array<double, 3> arr(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline std::array<double, 2> arr(const core::Vec2& v) { return {v.x(), v.y()}; }
inline core::Vec3 vec(const std::array<double, 3>& a) { return core::Vec3(a[0], a[1], a[2]); }
inline core::Vec2 vec(const std::array<double, 2>& a) { return core::Vec2(a[0], a[1]); }
inline core::TaskState task(std::uint8_t s) { return s <= 4 ? static_cast<core::TaskState>(s) : core::TaskState::Init; }

inline idl::SwarmEntry to_idl(const core::SwarmEntry& e) {
  idl::SwarmEntry d;
  d.agent_id(e.agent_id);
  d.swarm_id(e.swarm_id);
  d.stamp(e.stamp);
  d.seq(e.seq);
  d.state(static_cast<std::uint8_t>(e.state));
  d.r_o(arr(e.r_o));
  d.v_o(arr(e.v_o));
  d.u_o(arr(e.u_o));
  d.rank(e.rank);
  d.waypoint(e.waypoint);
  d.sigma_kept(std::vector<std::uint32_t>(e.sigma_kept.begin(), e.sigma_kept.end()));
  d.claim_key(e.claim_key);
  d.claim_id(e.claim_id);
  d.claim_hops(e.claim_hops);
  return d;
}
inline core::SwarmEntry from_idl(const idl::SwarmEntry& d) {
  core::SwarmEntry e;
  e.agent_id = d.agent_id();
  e.swarm_id = d.swarm_id();
  e.stamp = d.stamp();
  e.seq = d.seq();
  e.state = task(d.state());
  e.r_o = vec(d.r_o());
  e.v_o = vec(d.v_o());
  e.u_o = vec(d.u_o());
  e.rank = d.rank();
  e.waypoint = d.waypoint();
  e.sigma_kept.assign(d.sigma_kept().begin(), d.sigma_kept().end());
  e.claim_key = d.claim_key();
  e.claim_id = d.claim_id();
  e.claim_hops = d.claim_hops();
  return e;
}
inline idl::AgentState to_idl(const core::AgentState& s) {
  idl::AgentState d;
  d.id(s.id);
  d.tick(s.tick);
  d.t(s.t);
  d.r_o(arr(s.r_o));
  d.v_o(arr(s.v_o));
  return d;
}
inline core::AgentState from_idl(const idl::AgentState& d) {
  core::AgentState s;
  s.id = d.id();
  s.tick = d.tick();
  s.t = d.t();
  s.r_o = vec(d.r_o());
  s.v_o = vec(d.v_o());
  return s;
}
inline idl::Perception to_idl(const core::Perception& p) {
  idl::Perception d;
  d.id(p.id);
  d.tick(p.tick);
  for (const auto& a : p.agents) {
    idl::SensedAgent s;
    s.id(a.id);
    s.r_rel(arr(a.r_rel));
    s.down_rel(a.down_rel);
    d.agents().push_back(s);
  }
  d.has_obstacle(p.has_obstacle);
  d.obstacle_rel(arr(p.obstacle_rel));
  return d;
}
inline core::Perception from_idl(const idl::Perception& d) {
  core::Perception p;
  p.id = d.id();
  p.tick = d.tick();
  for (const auto& s : d.agents()) p.agents.push_back({s.id(), vec(s.r_rel()), s.down_rel()});
  p.has_obstacle = d.has_obstacle();
  p.obstacle_rel = vec(d.obstacle_rel());
  return p;
}
inline idl::Command to_idl(const core::Command& c) {
  idl::Command d;
  d.id(c.id);
  d.tick(c.tick);
  d.u_o(arr(c.u_o));
  d.state(static_cast<std::uint8_t>(c.state));
  d.finished(c.finished);
  return d;
}
inline core::Command from_idl(const idl::Command& d) {
  core::Command c;
  c.id = d.id();
  c.tick = d.tick();
  c.u_o = vec(d.u_o());
  c.state = task(d.state());
  c.finished = d.finished();
  return c;
}
inline idl::Tick to_idl(const core::Tick& t) {
  idl::Tick d;
  d.k(t.k);
  d.t(t.t);
  d.alive(std::vector<std::uint32_t>(t.alive.begin(), t.alive.end()));
  return d;
}
inline core::Tick from_idl(const idl::Tick& d) {
  core::Tick t;
  t.k = d.k();
  t.t = d.t();
  t.alive.assign(d.alive().begin(), d.alive().end());
  return t;
}
inline idl::RunEvent to_idl(const core::RunEvent& e) {
  idl::RunEvent d;
  d.t(e.t);
  d.id(e.id);
  d.kind(e.kind);
  d.detail(e.detail);
  return d;
}
inline core::RunEvent from_idl(const idl::RunEvent& d) { return {d.t(), d.id(), d.kind(), d.detail()}; }

// Parses "a.b.c.d:port"; `field` names the configuration field in the error.
inline void parse_locator(const std::string& s, std::string& ip, std::uint16_t& port,
                          const char* field = "DdsConfig.discovery_server") {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::invalid_argument(std::string(field) + " = \"" + s + "\": expected ipv4:port");
  }
  ip = s.substr(0, colon);
  const long p = std::strtol(s.c_str() + colon + 1, nullptr, 10);
  if (p <= 0 || p > 65535) throw std::invalid_argument(std::string(field) + " = \"" + s + "\": bad port");
  port = static_cast<std::uint16_t>(p);
}

inline std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

}  // namespace swarmnav::transport::dds_detail
