#include "swarmnav/transport/identity_book.hpp"

#include <algorithm>
#include <cstdlib>

namespace swarmnav::transport {

std::string identity_claim(const Sender& who) {
  if (who.kind == Sender::Kind::Sim) return "sim";
  if (who.kind == Sender::Kind::Agent) return "agent:" + std::to_string(who.id);
  return "";
}

std::optional<Sender> parse_identity_claim(const std::string& claim) {
  if (claim == "sim") return Sender::sim();
  const std::string prefix = "agent:";
  if (claim.size() <= prefix.size() || claim.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string digits = claim.substr(prefix.size());
  if (digits.size() > 10 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const unsigned long long v = std::strtoull(digits.c_str(), nullptr, 10);
  if (v > 0xffffffffULL) return std::nullopt;
  return Sender::agent(static_cast<core::AgentId>(v));
}

std::string IdentityBook::key_of(const Sender& s) { return identity_claim(s); }

void IdentityBook::reserve(const Sender& own) {
  std::lock_guard<std::mutex> lock(mu_);
  reserved_ = key_of(own);
}

void IdentityBook::discovered(const Key& p, const std::string& claim) {
  const auto who = parse_identity_claim(claim);
  if (!who) return;
  const std::string id = key_of(*who);
  std::lock_guard<std::mutex> lock(mu_);
  if (id == reserved_) return;
  auto& list = claims_[id];
  for (const Claim& c : list)
    if (c.p == p) return;  // the same participant announced again
  auto l = left_.find(p);
  const bool returning = l != left_.end() && l->second == id;  // held id before it left: not a newcomer
  list.push_back({p, !sealed_ || returning});
  if (!bound_.count(id) && (!sealed_ || returning)) bind_next(id);
}

void IdentityBook::removed(const Key& p) {
  std::lock_guard<std::mutex> lock(mu_);
  auto b = by_participant_.find(p);
  std::string freed;
  if (b != by_participant_.end()) {
    freed = key_of(b->second);
    by_participant_.erase(b);
    bound_.erase(freed);
    left_[p] = freed;
  }
  for (auto& [id, list] : claims_)
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Claim& c) { return c.p == p; }), list.end());
  if (!freed.empty()) bind_next(freed);
}

void IdentityBook::seal() {
  std::lock_guard<std::mutex> lock(mu_);
  sealed_ = true;
}

Sender IdentityBook::who(const Key& p) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = by_participant_.find(p);
  return it == by_participant_.end() ? Sender::unbound() : it->second;
}

// Binds `id` to its earliest claimant still present that may take it (under mu_).
void IdentityBook::bind_next(const std::string& id) {
  auto it = claims_.find(id);
  if (it == claims_.end()) return;
  for (const Claim& c : it->second) {
    if (!c.before_seal) continue;
    if (by_participant_.count(c.p)) continue;  // bound to something else already (cannot claim twice)
    bound_[id] = c.p;
    by_participant_[c.p] = *parse_identity_claim(id);
    return;
  }
}

}  // namespace swarmnav::transport
