#pragma once
// Which participant speaks for whom (docs/TRANSPORT.md "Identities"). Every swarmnav participant
// announces its identity when it is discovered ("sim" or "agent:<id>", a property of its
// participant data, identity_claim()); the book binds each identity to one participant, and a
// receiver attributes a sample to the identity its writer's participant is bound to (Sender).
//
// The rule, first come first bound:
// - the first participant discovered that claims identity X is bound to X; a later one claiming
//   X while X is bound is refused (its samples are from an unbound writer), and so is a claim of
//   the receiver's own identity (reserve());
// - until seal() (the run has started: the sim published tick 0, an agent accepted its first tick),
//   a bound participant that leaves (removed, dropped) frees X for the earliest participant still
//   present that claimed X before (an agent that re-created its participant, rejoin);
// - after seal(), no participant discovered later is ever bound; a claim made before the seal
//   still takes over a freed X;
// - a participant that was bound to X and left (its lease expired: a process frozen longer than
//   the 2 s participant lease, a pause fault in real time) takes X back when it is discovered
//   again with the same GUID prefix, before or after the seal, if nobody took X meanwhile: it is
//   the same participant, not a newcomer.
// Limit: without DDS-Security nothing proves a claim. A rogue discovered before the genuine
// participant, or present before the seal when the genuine one leaves, is bound instead.
// Pure and thread-safe (discovery callbacks come on Fast DDS's threads).
#include "swarmnav/core/messages.hpp"
#include "swarmnav/transport/sample_check.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::transport {

/// "sim", or "agent:<id>" (decimal id): the claim of a sim or agent participant.
std::string identity_claim(const Sender& who);
/// The identity a claim names; nullopt if it is not a claim ("", "agent:", "agent:x", ...).
std::optional<Sender> parse_identity_claim(const std::string& claim);

class IdentityBook {
 public:
  using Key = std::array<std::uint8_t, 12>;  ///< a participant (its RTPS GUID prefix)

  /// The receiver's own identity: never bound to another participant.
  void reserve(const Sender& own);
  /// Participant `p` was discovered, claiming `claim` (the announced text; "" if none).
  void discovered(const Key& p, const std::string& claim);
  /// Participant `p` left (removed or dropped).
  void removed(const Key& p);
  /// The handshake is over: participants discovered from now on are never bound.
  void seal();
  /// The identity `p` is bound to, or Sender::unbound().
  Sender who(const Key& p) const;

 private:
  struct Claim {
    Key p;
    bool before_seal;
  };
  static std::string key_of(const Sender& s);
  void bind_next(const std::string& id);

  mutable std::mutex mu_;
  bool sealed_ = false;
  std::string reserved_;
  std::map<std::string, std::vector<Claim>> claims_;  // identity -> participants claiming it, in discovery order
  std::map<std::string, Key> bound_;                  // identity -> its participant
  std::map<Key, Sender> by_participant_;              // bound participant -> identity
  std::map<Key, std::string> left_;                   // participant that left -> the identity it held
};

}  // namespace swarmnav::transport
