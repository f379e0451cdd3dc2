// Fuzz target: the sample validator (transport/sample_check.hpp) on any sequence of samples, as a
// hostile participant could send them, against the default mission's limits
// (scenario::sample_limits). The input is read as a stream of records: a kind byte, a sender byte,
// then the sample's fields as raw bytes (every bit pattern of a double, NaN and 1e300 included).
// Properties: no crash or sanitizer report; an accepted sample has only finite numbers within the
// limits and speaks for its sender; from one sender, accepted entry seqs and ticks only increase.
#include "fuzz_check.hpp"
#include "swarmnav/scenario/sample_limits.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>

namespace {

namespace tr = swarmnav::transport;
namespace core = swarmnav::core;

// Pulls fixed-size values off the input; zeros once it is used up.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    const std::size_t k = std::min(sizeof(T), n);
    std::memcpy(&v, p, k);
    p += k, n -= k;
    return v;
  }
  core::Vec3 vec3() {
    const double a = take<double>(), b = take<double>(), c = take<double>();
    return core::Vec3(a, b, c);
  }
  std::string text(std::size_t max) {
    const std::size_t k = std::min<std::size_t>(take<std::uint8_t>() % (max + 1), n);
    std::string s(reinterpret_cast<const char*>(p), k);
    p += k, n -= k;
    return s;
  }
};

const tr::SampleLimits& limits() {
  static const tr::SampleLimits l = swarmnav::scenario::sample_limits(swarmnav::scenario::default_outdoor_scenario());
  return l;
}

bool in_box(const core::Vec3& r) {
  const auto& l = limits();
  return (r.array() >= l.box_min.array()).all() && (r.array() <= l.box_max.array()).all();
}

bool may_speak(tr::Sender from, tr::Sender as) { return !tr::identity_check(from, as).has_value(); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b{data, size};
  tr::SampleValidator v(limits(), /*self=*/2);
  std::map<core::AgentId, std::set<std::uint64_t>> accepted_seqs;  // per agent, every seq accepted
  std::uint64_t last_tick = 0;
  bool have_tick = false;
  while (b.n > 0) {
    const std::uint8_t kind = b.take<std::uint8_t>() % 7;
    const std::uint8_t who = b.take<std::uint8_t>();
    const tr::Sender from = who % 4 == 0   ? tr::Sender::any()
                            : who % 4 == 1 ? tr::Sender::unbound()
                            : who % 4 == 2 ? tr::Sender::sim()
                                           : tr::Sender::agent(who / 4 % 12);
    switch (kind) {
      case 0: {
        core::SwarmEntry e;
        e.agent_id = b.take<std::uint8_t>() % 12;
        e.swarm_id = b.take<std::uint8_t>() % 3;
        e.stamp = b.take<double>();
        e.seq = b.take<std::uint64_t>() % 4096;
        e.state = static_cast<core::TaskState>(b.take<std::uint8_t>() % 6);
        e.r_o = b.vec3(), e.v_o = b.vec3(), e.u_o = b.vec3();
        e.rank = b.take<std::int32_t>();
        e.waypoint = b.take<std::int32_t>();
        if (b.take<std::uint8_t>() % 2) {  // half the entries carry a claim (indoor failover), any bytes
          e.claim_key = b.take<std::int8_t>();
          e.claim_id = b.take<std::uint8_t>() % 12;
          e.claim_hops = b.take<std::int8_t>();
        }
        if (!v.entry(e, from)) {
          SWARMNAV_FUZZ_CHECK(e.claim_id != 0 || (e.claim_key == 0 && e.claim_hops == 0),
                              "an accepted entry without a claim has claim key and hops 0");
          SWARMNAV_FUZZ_CHECK(e.claim_id == 0 || (e.claim_key >= 0 && e.claim_hops >= 0 &&
                                                    static_cast<std::size_t>(e.claim_hops) < limits().agents.size()),
                              "an accepted claim has key >= 0 and hops in [0, N)");
          SWARMNAV_FUZZ_CHECK(e.r_o.allFinite() && e.v_o.allFinite() && e.u_o.allFinite() && std::isfinite(e.stamp),
                              "an accepted entry is finite");
          SWARMNAV_FUZZ_CHECK(in_box(e.r_o), "an accepted entry lies in the box");
          SWARMNAV_FUZZ_CHECK(e.v_o.cwiseAbs().maxCoeff() <= limits().v_max, "an accepted entry's velocity is bounded");
          SWARMNAV_FUZZ_CHECK(may_speak(from, tr::Sender::agent(e.agent_id)), "an entry speaks for its writer");
          // Late entries are accepted (SampleValidator's 64-seq window), duplicates never.
          std::set<std::uint64_t>& seen = accepted_seqs[e.agent_id];
          SWARMNAV_FUZZ_CHECK(!seen.count(e.seq), "no seq of an agent is accepted twice");
          SWARMNAV_FUZZ_CHECK(seen.empty() || e.seq + 64 > *seen.rbegin(),
                              "an accepted seq is within 64 of the newest");
          seen.insert(e.seq);
        }
        break;
      }
      case 1: {
        core::AgentState s;
        s.id = b.take<std::uint8_t>() % 12;
        s.tick = b.take<std::uint64_t>() % 4096;
        s.t = b.take<double>();
        s.r_o = b.vec3(), s.v_o = b.vec3();
        if (!v.state(s, from)) {
          SWARMNAV_FUZZ_CHECK(s.r_o.allFinite() && s.v_o.allFinite() && in_box(s.r_o), "an accepted state is bounded");
          SWARMNAV_FUZZ_CHECK(may_speak(from, tr::Sender::sim()), "a state comes from the sim");
        }
        break;
      }
      case 2: {
        core::Perception p;
        p.id = b.take<std::uint8_t>() % 12;
        p.tick = b.take<std::uint64_t>() % 4096;
        const int k = b.take<std::uint8_t>() % 5;
        for (int a = 0; a < k; ++a) {
          const core::AgentId j = b.take<std::uint8_t>() % 12;
          const double x = b.take<double>(), y = b.take<double>(), down = b.take<double>();
          p.agents.push_back({j, core::Vec2(x, y), down});
        }
        p.has_obstacle = b.take<std::uint8_t>() & 1;
        p.obstacle_rel = core::Vec2(b.take<double>(), b.take<double>());
        if (!v.perception(p, from)) {
          for (const auto& a : p.agents)
            SWARMNAV_FUZZ_CHECK(a.r_rel.allFinite() && std::isfinite(a.down_rel), "an accepted perception is finite");
          SWARMNAV_FUZZ_CHECK(may_speak(from, tr::Sender::sim()), "a perception comes from the sim");
        }
        break;
      }
      case 3: {
        core::Tick t;
        t.k = b.take<std::uint64_t>() % 4096;
        t.t = b.take<double>();
        const int k = b.take<std::uint8_t>() % 12;
        for (int a = 0; a < k; ++a) t.alive.push_back(b.take<std::uint8_t>() % 12);
        if (!v.tick(t, from)) {
          SWARMNAV_FUZZ_CHECK(std::isfinite(t.t), "an accepted tick has a finite time");
          SWARMNAV_FUZZ_CHECK(!have_tick || t.k > last_tick, "accepted ticks increase");
          SWARMNAV_FUZZ_CHECK(std::is_sorted(t.alive.begin(), t.alive.end()), "an accepted alive list is sorted");
          SWARMNAV_FUZZ_CHECK(may_speak(from, tr::Sender::sim()), "a tick comes from the sim");
          last_tick = t.k, have_tick = true;
        }
        break;
      }
      case 4: {
        core::Command c;
        c.id = b.take<std::uint8_t>() % 12;
        c.tick = b.take<std::uint64_t>();
        c.u_o = b.vec3();
        c.state = static_cast<core::TaskState>(b.take<std::uint8_t>() % 6);
        c.finished = b.take<std::uint8_t>() & 1;
        if (!v.command(c, from)) {
          SWARMNAV_FUZZ_CHECK(c.u_o.allFinite() && c.u_o.cwiseAbs().maxCoeff() <= limits().u_max,
                              "an accepted command is bounded");
          SWARMNAV_FUZZ_CHECK(c.tick <= limits().last_tick, "an accepted command's tick is within the run");
          SWARMNAV_FUZZ_CHECK(may_speak(from, tr::Sender::agent(c.id)), "a command speaks for its writer");
        }
        break;
      }
      case 5: {
        core::RunEvent e;
        e.t = b.take<double>();
        e.id = b.take<std::uint8_t>() % 12;
        e.kind = b.text(16);
        e.detail = b.text(64);
        if (!v.event(e, from)) SWARMNAV_FUZZ_CHECK(std::isfinite(e.t), "an accepted event has a finite time");
        break;
      }
      default:
        v.own_tick(b.take<std::uint64_t>() % 4096);
        break;
    }
  }
  return 0;
}
