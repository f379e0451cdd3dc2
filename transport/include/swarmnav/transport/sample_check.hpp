#pragma once
// What a process accepts from the network (docs/TRANSPORT.md section 10). Every sample a DdsBus
// receives (swarm entries, agent states, perceptions, commands, ticks, run events) goes through a
// SampleValidator before it reaches an algorithm or the world; a rejected sample is dropped and
// counted per cause (RejectCounter), never passed on. Pure: no transport, no clock (the receiver
// tells it its own tick; the log rate takes the time as an argument), no I/O.
//
// Identity: the transport says who wrote a sample (Sender: the identity its writer's participant is
// bound to, docs/TRANSPORT.md "Identities"); the validator's last rule is who may say what: a
// command, event or entry of agent i only from agent i, a tick, state or perception only from the
// sim. Sender::any() (identities not bound) passes that rule.
//
// Order of the checks, the first failing one is the cause: finite numbers, physical bounds (position,
// velocity, input), ids (agent, swarm), structure, tick / seq window, never backwards, stamps,
// identity. The sender's history (its last seq or tick) moves on only for an accepted sample, so a
// rejected one cannot push a genuine one out.
#include "swarmnav/core/messages.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace swarmnav::transport {

enum class RejectCause : std::uint8_t {
  NonFinite,     ///< a NaN or infinite number
  Position,      ///< a position (or relative position) outside SampleLimits' box
  Velocity,      ///< a velocity component beyond SampleLimits::v_max
  Input,         ///< an input component beyond SampleLimits::u_max
  UnknownAgent,  ///< an agent id not in the mission (or not the receiver's own on its own topic)
  UnknownSwarm,  ///< an entry of another swarm (swarm_id)
  Malformed,     ///< structure: task state out of range, unsorted or duplicate id list, event kind not a kind
  TickWindow,    ///< tick or seq beyond the run's last tick or outside the window around the receiver's own
  Backwards,  ///< tick or seq not newer than the last one accepted from that sender (entries: one already accepted, or
              ///< 64 or more older than the newest)
  FutureStamp,    ///< time stamp later than the receiver's clock allows
  StaleStamp,     ///< time stamp older than SampleLimits::max_age (or before 0)
  UnboundWriter,  ///< its writer's participant holds no identity (announced none, or one already bound)
  WrongWriter,    ///< its writer is bound to another identity than the one the sample speaks for
};
inline constexpr std::size_t kRejectCauses = 13;
/// "non_finite", "position", "velocity", "input", "unknown_agent", "unknown_swarm", "malformed",
/// "tick_window", "backwards", "future_stamp", "stale_stamp", "unbound_writer", "wrong_writer".
const char* to_string(RejectCause c);

/// What a receiver accepts. The defaults accept every finite value; scenario::sample_limits() gives
/// a run's (docs/TRANSPORT.md section 10 says how each bound is derived from the scenario).
struct SampleLimits {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<core::AgentId> agents;                 ///< the mission's ids, sorted; empty: any id
  std::uint32_t swarm_id = 0;                        ///< the receiver's swarm (4.3.1); 0: any
  core::Vec3 box_min = core::Vec3::Constant(-kInf);  ///< m, world NED, smallest position per axis
  core::Vec3 box_max = core::Vec3::Constant(kInf);   ///< m, world NED, largest position per axis
  double v_max = kInf;                               ///< m/s, largest |velocity component|, > 0
  double u_max = kInf;                               ///< largest |input component|: m/s² outdoors, m per step indoors
  double rel_max = kInf;                             ///< m, largest |relative position| in a perception, > 0
  double Ts = 0.1;                                   ///< s, tick period: a tick's stamp is k·Ts, > 0
  std::uint64_t last_tick = ~std::uint64_t{0} - 1;   ///< the run's last possible tick (duration / Ts)
  std::uint64_t window = std::uint64_t{1} << 40;     ///< ticks around the receiver's own tick K
  double max_age = kInf;                             ///< s, an entry stamped before K·Ts − max_age is stale (T_msg)
  std::size_t max_detail = 65536;                    ///< bytes, longest event detail
};

/// Who wrote a sample, as the transport knows it (docs/TRANSPORT.md "Identities").
struct Sender {
  enum class Kind : std::uint8_t { Any, Unbound, Sim, Agent } kind = Kind::Any;
  core::AgentId id = 0;  ///< Agent only
  static Sender any() { return {Kind::Any, 0}; }
  static Sender unbound() { return {Kind::Unbound, 0}; }
  static Sender sim() { return {Kind::Sim, 0}; }
  static Sender agent(core::AgentId i) { return {Kind::Agent, i}; }
};

/// The identity rule alone: nullopt when `from` may speak as `as` (Any always may).
std::optional<RejectCause> identity_check(Sender from, Sender as);

/// One receiver's checks. `self` is the receiving agent's id (0 for the sim). Not thread-safe,
/// except the const content checks.
class SampleValidator {
 public:
  explicit SampleValidator(SampleLimits limits = {}, core::AgentId self = 0);
  const SampleLimits& limits() const { return limits_; }

  /// The receiver's own clock moved to tick k (the sim published tick k; an agent made its entry of
  /// seq k). The reference K = the greatest of these and of the ticks accepted.
  void own_tick(std::uint64_t k);
  /// K, if the receiver has a clock yet (before it, windows and ages are not checked).
  std::optional<std::uint64_t> reference() const;

  /// Content of an entry only (numbers, bounds, ids): what the sim's relay checks, thread-safe.
  std::optional<RejectCause> entry_content(const core::SwarmEntry& e) const;

  // Full checks; nullopt = accepted (and the sender's history has moved on).
  std::optional<RejectCause> entry(const core::SwarmEntry& e, Sender from);
  std::optional<RejectCause> state(const core::AgentState& s, Sender from);
  /// The perception's own fields (its `heard` entries go through entry(), vouched by the sim).
  std::optional<RejectCause> perception(const core::Perception& p, Sender from);
  std::optional<RejectCause> tick(const core::Tick& t, Sender from);
  std::optional<RejectCause> command(const core::Command& c, Sender from);
  std::optional<RejectCause> event(const core::RunEvent& e, Sender from);

 private:
  bool known(core::AgentId id) const;
  std::optional<RejectCause> position(const core::Vec3& r) const;
  std::optional<RejectCause> in_window(std::uint64_t k) const;
  std::optional<RejectCause> stamp(double t, bool check_age) const;

  SampleLimits limits_;
  core::AgentId self_;
  bool have_ref_ = false;
  std::uint64_t ref_ = 0;
  // Entries accepted per agent: the newest seq and a mask of the 64 seqs up to it (bit i: newest - i),
  // the anti-replay window of IPsec (RFC 4303, 3.4.3). A reliable reader has been seen to hand out
  // seq s + 1 of a writer before seq s (Fast DDS 2.9.1 with DDS-Security, while a participant
  // without a certificate tried to join); s is genuine, not a duplicate, and a lockstep tick waits
  // for it, so it is accepted. The channel model's deliveries do not depend on arrival order.
  struct SeqWindow {
    std::uint64_t newest = 0;
    std::uint64_t seen = 0;
  };
  std::map<core::AgentId, SeqWindow> entries_seen_;
  std::map<core::AgentId, std::uint64_t> last_command_;
  std::optional<std::uint64_t> last_state_, last_perception_, last_tick_;
};

/// Rejections per cause, and whether to log one (thread-safe). The first kBurst of each cause are
/// logged, then at most one per kPeriod seconds per cause, which says how many went unlogged since:
/// a flood of forged samples writes a few lines per second, not one per sample.
class RejectCounter {
 public:
  static constexpr std::uint64_t kBurst = 5;
  static constexpr double kPeriod = 1.0;  ///< s
  using Counts = std::array<std::uint64_t, kRejectCauses>;

  /// Counts one rejection at time now_s (any monotonic clock, s). True when it should be logged;
  /// then *unlogged (if given) = the rejections of that cause not logged since the last line.
  bool add(RejectCause c, double now_s, std::uint64_t* unlogged = nullptr);
  Counts counts() const;
  std::uint64_t total() const;

 private:
  mutable std::mutex mu_;
  Counts counts_{};
  Counts unlogged_{};
  std::array<double, kRejectCauses> last_log_{};
};

}  // namespace swarmnav::transport
