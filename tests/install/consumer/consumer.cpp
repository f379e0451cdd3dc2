// Prints the formation of a 7-agent swarm (thesis 4.3.2) and the slots of its 6 followers, one line
// each: "formation N M", "slot <follower> <slot>".
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/agent/formation.hpp"

#include <cstdio>
#include <vector>

int main() {
  constexpr int kAgents = 7;
  constexpr double kSpacing = 5.0;  // m, d_r (Table 4.3)
  const swarmnav::agent::Formation f = swarmnav::agent::make_formation(kAgents, kSpacing, 0.0);
  std::printf("formation %d %d\n", f.n_agents, f.m);
  std::vector<Eigen::Vector2d> followers;
  for (int i = 0; i < kAgents - 1; ++i) followers.emplace_back(0.0, 1.5 * (i + 1));
  const std::vector<int> slots = swarmnav::agent::assign_slots(followers, Eigen::Vector2d::Zero(), f);
  for (std::size_t i = 0; i < slots.size(); ++i) std::printf("slot %zu %d\n", i, slots[i]);
  return 0;
}
