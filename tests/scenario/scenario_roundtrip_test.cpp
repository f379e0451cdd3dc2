// to_yaml writes the scenario as run; loading it back gives an equal Scenario (property tested on
// random scenarios), and equality sees every field.
#include "swarmnav/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <random>

namespace sc = swarmnav::scenario;

namespace {
constexpr int kRandomCases = 200;

sc::Scenario reload(const sc::Scenario& s) { return sc::load_scenario_text(sc::to_yaml(s), "roundtrip.yaml"); }

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A valid outdoor scenario with every number drawn at random inside its range (arbitrary bits,
// not round decimals, so that the text form must be exact).
sc::Scenario random_outdoor(std::mt19937_64& rng) {
  auto s = sc::default_outdoor_scenario(2 + static_cast<int>(rng() % 11));  // 2..12 agents (>= kMinAgents)
  s.name = "case \"" + std::to_string(rng() % 1000) + "\"\tquoted";
  s.clock = rng() % 2 ? sc::ClockMode::Lockstep : sc::ClockMode::Realtime;
  s.on_failure = rng() % 2 ? sc::FailurePolicy::Hover : sc::FailurePolicy::Land;
  s.seed = rng();
  s.swarm_id = static_cast<std::uint32_t>(rng());
  s.duration = uniform(rng, 10.0, 1000.0);
  s.lockstep_timeout = uniform(rng, 0.01, 10.0);
  auto& o = s.outdoor;
  o.Ts = uniform(rng, 0.01, 0.2);
  o.d_q = uniform(rng, 0.1, 0.5);
  o.d_c = o.d_q + uniform(rng, 0.01, 2.0);
  o.d_r = o.d_c + uniform(rng, 0.01, 5.0);
  o.alpha_deg = uniform(rng, -180.0, 180.0);
  o.T_for = uniform(rng, 1.0, 100.0);
  o.control.p_v1 = uniform(rng, 0.01, 0.5);
  o.control.p_v2 = uniform(rng, o.control.p_v1, 0.99);
  o.control.eps_lim = uniform(rng, 0.0, 0.3);
  s.channel.tau_com = uniform(rng, 0.0, 1.0);
  s.channel.jitter = uniform(rng, 0.0, 0.1);
  s.channel.loss = uniform(rng, 0.0, 0.99);
  s.channel.burst_length = uniform(rng, 1.0, 20.0);
  s.channel.d_com = uniform(rng, 1.0, 1e4);
  for (std::size_t k = 0; k < s.agents.size(); ++k)
    s.agents[k].home_o = Eigen::Vector3d(uniform(rng, -1, 1), o.d_q * 2.0 * k, uniform(rng, -10, -1));
  s.leader = s.agents[rng() % s.agents.size()].id;
  s.waypoints.clear();
  const int n_wp = 1 + static_cast<int>(rng() % 6);
  for (int k = 0; k < n_wp; ++k)
    s.waypoints.emplace_back(uniform(rng, -50, 50), uniform(rng, -50, 50), uniform(rng, -20, 0));
  const int n_faults = static_cast<int>(rng() % 4);
  for (int k = 0; k < n_faults; ++k)
    s.faults.push_back({uniform(rng, 0.0, s.duration), s.agents[rng() % s.agents.size()].id, "kill"});
  std::sort(s.faults.begin(), s.faults.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return s;
}

sc::Scenario random_indoor(std::mt19937_64& rng) {
  auto s = sc::default_indoor_corridor(rng() % 2 ? "straight" : "L", uniform(rng, 0.4, 1.2),
                                       2 + static_cast<int>(rng() % 49), rng());
  auto& p = s.indoor;
  p.d_c = uniform(rng, 0.1, 0.4);
  p.d_n = p.d_c + uniform(rng, 0.1, 1.0);
  p.d_s = p.d_n + uniform(rng, 0.1, 2.0);
  p.l_n = uniform(rng, 0.01, p.d_n - 0.001);
  p.l_c = p.d_c + uniform(rng, 0.01, 1.0);
  p.phi_d = uniform(rng, 0.01, 0.7);
  p.alpha_com = uniform(rng, 0.01, 0.99);
  s.random_init.trials = 1 + static_cast<int>(rng() % 30);
  if (rng() % 2) s.random_init.area = std::array<double, 4>{-1.0, -2.0, uniform(rng, 0, 3), uniform(rng, 0, 3)};
  if (rng() % 2) s.map.segments.push_back({uniform(rng, -5, 5), 0.0, uniform(rng, 6, 9), 1.0});
  if (rng() % 2) s.map.polygons.push_back({{0.0, 0.0}, {1.0, uniform(rng, 0, 1)}, {0.0, 2.0}});
  if (rng() % 2) s.waypoints = {{0.5, 0.25, 0.0}, {uniform(rng, 1, 10), uniform(rng, 1, 10), 0.0}};
  return s;
}
}  // namespace

TEST(ScenarioRoundTrip, DefaultOutdoor) {
  const auto s = sc::default_outdoor_scenario();
  EXPECT_EQ(reload(s), s);
}

TEST(ScenarioRoundTrip, DefaultIndoorCorridorAndBuilding) {
  const auto corridor = sc::default_indoor_corridor("L", 0.6, 30, 9);
  EXPECT_EQ(reload(corridor), corridor);
  const auto building = sc::default_indoor_building();
  EXPECT_EQ(reload(building), building);
}

TEST(ScenarioRoundTrip, RelayTopology) {
  auto s = sc::default_outdoor_scenario();
  s.transport.topology = sc::Topology::Relay;
  EXPECT_EQ(reload(s), s);
}

// The default topology is not written, so the scenario.yaml of a run without the key is unchanged;
// relay is.
TEST(ScenarioEmit, TopologyWrittenOnlyWhenNotTheDefault) {
  auto s = sc::default_outdoor_scenario();
  EXPECT_EQ(sc::to_yaml(s).find("transport:"), std::string::npos);
  s.transport.topology = sc::Topology::Relay;
  EXPECT_NE(sc::to_yaml(s).find("transport:\n  topology: relay"), std::string::npos);
}

TEST(ScenarioLoad, TopologyDefaultsToP2pAndReadsRelay) {
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\n", "t.yaml").transport.topology, sc::Topology::P2p);
  EXPECT_EQ(sc::load_scenario_text("mode: indoor\ntransport:\n  topology: relay\n", "t.yaml").transport.topology,
            sc::Topology::Relay);
}

TEST(ScenarioRoundTrip, RandomOutdoorScenarios) {
  std::mt19937_64 rng(20261212);
  for (int k = 0; k < kRandomCases; ++k) {
    const auto s = random_outdoor(rng);
    ASSERT_NO_THROW(sc::validate(s)) << "case " << k;
    const auto back = reload(s);
    ASSERT_EQ(back, s) << "case " << k << "\n" << sc::to_yaml(s);
  }
}

TEST(ScenarioRoundTrip, RandomIndoorScenarios) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < kRandomCases; ++k) {
    const auto s = random_indoor(rng);
    ASSERT_NO_THROW(sc::validate(s)) << "case " << k;
    const auto back = reload(s);
    ASSERT_EQ(back, s) << "case " << k << "\n" << sc::to_yaml(s);
  }
}

TEST(ScenarioRoundTrip, ExplicitIndoorHomes) {
  const auto s = sc::load_scenario_text(
      "mode: indoor\nagents:\n  list:\n    - {id: 3, home: [0.5, 0.25]}\n    - {id: 8, home: [1.5, 0.25]}\n", "h.yaml");
  EXPECT_FALSE(s.random_init.enabled);
  EXPECT_EQ(reload(s), s);
}

TEST(ScenarioRoundTrip, SecondWriteIsIdenticalText) {
  const auto s = sc::default_indoor_corridor("straight", 0.9, 30, 1);
  EXPECT_EQ(sc::to_yaml(reload(s)), sc::to_yaml(s));
}

// Equality must see a change in any single parameter, else the round trip proves nothing.
TEST(ScenarioEquality, SeesEveryParameter) {
  const auto base = sc::default_outdoor_scenario();
  std::vector<std::function<void(sc::Scenario&)>> edits = {
      [](sc::Scenario& s) { s.name += "x"; },
      [](sc::Scenario& s) { s.mode = sc::Mode::Indoor; },
      [](sc::Scenario& s) { s.clock = sc::ClockMode::Realtime; },
      [](sc::Scenario& s) { s.seed += 1; },
      [](sc::Scenario& s) { s.duration += 1; },
      [](sc::Scenario& s) { s.swarm_id += 1; },
      [](sc::Scenario& s) { s.agents[1].home_o.z() += 1; },
      [](sc::Scenario& s) { s.agents[1].id = 99; },
      [](sc::Scenario& s) { s.leader = 2; },
      [](sc::Scenario& s) { s.waypoints[2].x() += 1; },
      [](sc::Scenario& s) { s.outdoor.T_end += 1; },
      [](sc::Scenario& s) { s.outdoor.control.K_Wt += 1; },
      [](sc::Scenario& s) { s.indoor.alpha_lcon -= 0.1; },
      [](sc::Scenario& s) { s.channel.burst_length += 1; },
      [](sc::Scenario& s) { s.map.width += 1; },
      [](sc::Scenario& s) { s.map.builtin = "building"; },
      [](sc::Scenario& s) { s.random_init.trials += 1; },
      [](sc::Scenario& s) {
        s.random_init.area = std::array<double, 4>{0, 0, 1, 1};
      },
      [](sc::Scenario& s) {
        s.faults.push_back({1.0, 2, "kill"});
      },
      [](sc::Scenario& s) { s.on_failure = sc::FailurePolicy::Land; },
      [](sc::Scenario& s) { s.lockstep_timeout += 1; },
      [](sc::Scenario& s) { s.transport.topology = sc::Topology::Relay; },
  };
  for (std::size_t k = 0; k < edits.size(); ++k) {
    auto s = base;
    edits[k](s);
    EXPECT_NE(s, base) << "edit " << k;
  }
}

TEST(ScenarioEquality, IgnoresSource) {
  auto s = sc::default_outdoor_scenario();
  auto t = s;
  t.source = "elsewhere.yaml";
  EXPECT_EQ(s, t);
}

TEST(ScenarioLoad, FaultsAreSortedByTime) {
  const auto s =
      sc::load_scenario_text("mode: outdoor\nfaults:\n  - {t: 50, agent: 3}\n  - {t: 20, agent: 1}\n", "f.yaml");
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_DOUBLE_EQ(s.faults[0].t, 20.0);
  EXPECT_EQ(s.faults[1].agent, 3u);
  EXPECT_EQ(s.faults[1].kind, "kill");
}

TEST(ScenarioLoad, CountAndSpacingGenerateHomesAlongEast) {
  constexpr double kSpacing = 2.5;
  const auto s = sc::load_scenario_text(
      "mode: outdoor\nagents:\n  count: 4\n  first_id: 10\n  spacing: 2.5\n  origin: [1, 2, -6]\n", "a.yaml");
  ASSERT_EQ(s.agents_count(), 4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(s.agents[k].id, static_cast<swarmnav::core::AgentId>(10 + k));
    EXPECT_EQ(s.agents[k].home_o, Eigen::Vector3d(1.0, 2.0 + kSpacing * k, -6.0));
  }
  EXPECT_EQ(s.leader, 10u);
}

TEST(ScenarioLoad, SpacingDefaultsToDi) {
  const auto s = sc::load_scenario_text("mode: outdoor\noutdoor:\n  d_i: 2.0\n", "d.yaml");
  EXPECT_DOUBLE_EQ(s.agents[1].home_o.y() - s.agents[0].home_o.y(), 2.0);
}

TEST(ScenarioLoad, ModeAloneGivesTheDefaultScenarioOfTheMode) {
  auto s = sc::load_scenario_text("mode: outdoor\nname: default_outdoor\n", "m.yaml");
  EXPECT_EQ(s, sc::default_outdoor_scenario());
  EXPECT_EQ(s.source, "m.yaml");
}

TEST(ScenarioLoad, NameDefaultsToFileStem) {
  EXPECT_EQ(sc::load_scenario_text("mode: outdoor\n", "dir/my_run.yaml").name, "my_run");
}

TEST(ScenarioLoad, IndoorRangeFollowsSensingRange) {
  const auto s = sc::load_scenario_text("mode: indoor\nindoor:\n  d_s: 1.5\n", "i.yaml");
  EXPECT_DOUBLE_EQ(s.channel.d_com, 1.5);
}

// Property: whatever the text, the loader either returns a valid scenario or throws ScenarioError
// (never another exception, never a crash). Texts are valid files with random edits.
TEST(ScenarioLoad, RandomlyCorruptedFilesGiveScenarioErrorOrValidScenario) {
  constexpr int kCases = 600;
  const std::string alphabet = "0123456789.-:[]{},# \n\tabcdefxyz\"'~!&*";
  const std::vector<std::string> bases = {sc::to_yaml(sc::default_outdoor_scenario()),
                                          sc::to_yaml(sc::default_indoor_corridor("L", 0.8, 10, 2))};
  std::mt19937_64 rng(77);
  int errors = 0;
  for (int k = 0; k < kCases; ++k) {
    std::string text = bases[k % bases.size()];
    const int n_edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < n_edits; ++e) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0:
          text[pos] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          text.erase(pos, 1 + rng() % 8);
          break;
        default:
          text.insert(pos, 1, alphabet[rng() % alphabet.size()]);
          break;
      }
    }
    try {
      const auto s = sc::load_scenario_text(text, "fuzz.yaml");
      ASSERT_NO_THROW(sc::validate(s)) << text;
    } catch (const sc::ScenarioError& e) {
      ++errors;
      ASSERT_EQ(std::string(e.what()).rfind("fuzz.yaml", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "non-ScenarioError " << e.what() << " for:\n" << text;
    }
  }
  EXPECT_GT(errors, 0);  // the edits do break files
}
