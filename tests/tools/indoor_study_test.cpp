// The indoor runner and studies (thesis 5.4): a reduced Fig. 5.13 study at w = 0.9 m, the success
// criteria of one run, the run folder, determinism across thread counts, the path fillet and the
// progress bar helpers.
#include "../support/cli.hpp"
#include "swarmnav/agent/indoor_path.hpp"
#include "swarmnav/scenario/configs.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/sim/indoor_runner.hpp"
#include "swarmnav/sim/map.hpp"
#include "swarmnav/sim/sensing.hpp"
#include "swarmnav/tools/progress.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using swarmnav::scenario::Scenario;
using swarmnav::sim::IndoorRunOptions;
using swarmnav::sim::run_indoor;
using Vec2 = Eigen::Vector2d;

namespace {

const IndoorRunOptions kNoRecord = [] {
  IndoorRunOptions o;
  o.record_every = 0;  // no run folder
  return o;
}();

constexpr double kWideCorridor = 0.9;  // m, the widest width of Fig. 5.13
constexpr int kAgents = 30;            // N of Fig. 5.13
constexpr int kReducedRuns = 3;        // seeds 1..3 per shape (the full study: docs/FIDELITY.md)

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("swarmnav_indoor_test_" + name);
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

// The widths the acceptance names (>= 0.8 m, both shapes); seeds 1-3 of the study.
TEST(IndoorStudy, ReducedStudyAtTheAcceptanceWidthsSucceedsInBothShapes) {
  constexpr double kAcceptanceWidth = 0.8;  // m, narrowest width with >= 90 % required
  for (const double w : {kAcceptanceWidth, kWideCorridor})
    for (const std::string shape : {"straight", "L"}) {
      for (int seed = 1; seed <= kReducedRuns; ++seed) {
        const Scenario s = swarmnav::scenario::default_indoor_corridor(shape, w, kAgents, seed);
        const auto r = run_indoor(swarmnav::scenario::indoor_sim_config(s), kNoRecord);
        EXPECT_TRUE(r.success) << shape << " w " << w << " seed " << seed << ": " << r.failure_cause << " at tick "
                               << r.failure_tick << " (" << r.failure_detail << ")";
      }
    }
}

TEST(IndoorStudy, RunAtWidestCorridorMeetsEverySuccessCriterion) {
  const Scenario s = swarmnav::scenario::default_indoor_corridor("straight", kWideCorridor, kAgents, 1);
  const auto r = run_indoor(swarmnav::scenario::indoor_sim_config(s), kNoRecord);
  ASSERT_TRUE(r.success) << r.failure_detail;
  EXPECT_EQ(r.passed, static_cast<std::size_t>(kAgents));  // every agent passed the end
  EXPECT_GE(r.min_pair_distance, s.indoor.d_c);            // (5.2) at every tick
  EXPECT_GE(r.min_wall_distance, s.indoor.d_o);            // (5.3) at every tick
  EXPECT_LT(r.max_rank, kAgents);                          // ranks stayed below N (connected)
  EXPECT_GE(r.rank_converged_tick, 1);
  EXPECT_LE(r.time, s.duration);
}

TEST(IndoorRunFolder, WritesEveryFileOfTheRunFolder) {
  Scenario s = swarmnav::scenario::default_indoor_corridor("L", kWideCorridor, 10, 2);
  s.duration = 1.0;  // 100 ticks: enough for the files, a time-limit failure is expected
  const fs::path dir = temp_dir("folder");
  IndoorRunOptions o;
  o.out_dir = dir.string();
  const auto r = run_indoor(swarmnav::scenario::indoor_sim_config(s), o);
  for (const char* f : {"scenario.yaml", "meta.json", "ticks.csv", "edges.csv", "events.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto meta = nlohmann::json::parse(slurp(dir / "meta.json"));
  EXPECT_EQ(meta["mode"], "indoor");
  EXPECT_FALSE(meta["walls"].empty());
  EXPECT_EQ(meta["agents"].size(), 10u);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["success"].get<bool>(), r.success);
  EXPECT_EQ(summary["failure_cause"], "time_limit");
  // ticks.csv: header + one row per agent for ticks 0..K.
  std::ifstream ticks(dir / "ticks.csv");
  std::string line;
  std::getline(ticks, line);
  EXPECT_EQ(line, "tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank");
  std::size_t rows = 0;
  while (std::getline(ticks, line)) ++rows;
  EXPECT_EQ(rows, 10u * (r.ticks + 1));
  // edges.csv: i < j on every row.
  std::ifstream edges(dir / "edges.csv");
  std::getline(edges, line);
  EXPECT_EQ(line, "tick,i,j");
  std::size_t erows = 0;
  while (std::getline(edges, line)) {
    unsigned long long k;
    unsigned i, j;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%u,%u", &k, &i, &j), 3) << line;
    EXPECT_LT(i, j);
    ++erows;
  }
  EXPECT_GT(erows, 0u);
  fs::remove_all(dir);
}

TEST(IndoorRunDeterminism, TwoThreadsGiveTheSameTicksAsOne) {
  // 80 agents: above the pool's serial cut-off, so the second thread really steps agents.
  Scenario s = swarmnav::scenario::default_indoor_building(80, 3);
  s.duration = 0.5;
  const fs::path d1 = temp_dir("t1"), d2 = temp_dir("t2");
  IndoorRunOptions o1, o2;
  o1.out_dir = d1.string();
  o2.out_dir = d2.string();
  o2.threads = 2;
  run_indoor(swarmnav::scenario::indoor_sim_config(s), o1);
  run_indoor(swarmnav::scenario::indoor_sim_config(s), o2);
  const std::string a = slurp(d1 / "ticks.csv"), b = slurp(d2 / "ticks.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "ticks.csv differs between 1 and 2 threads";
  EXPECT_TRUE(slurp(d1 / "edges.csv") == slurp(d2 / "edges.csv"));
  fs::remove_all(d1);
  fs::remove_all(d2);
}

TEST(IndoorRun, BuildingStartStatesSurviveTheFirstTicks) {
  // Building study (5.4), 100 agents, seeds 1-10: the initial states keep pairs >= d_c + 2 u_sat, so
  // the first ticks cannot bring a pair inside d_c. Seed 10 failed here by a collision at tick 1
  // when the draw allowed pairs down to d_c (docs/FIDELITY.md "Indoor world and sensing").
  constexpr int kBuildingAgents = 100;
  constexpr std::uint64_t kSeeds = 10;
  constexpr int kTicks = 5;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Scenario s = swarmnav::scenario::default_indoor_building(kBuildingAgents, seed);
    swarmnav::sim::IndoorRunner runner(swarmnav::scenario::indoor_sim_config(s), IndoorRunOptions{});
    for (int k = 0; k < kTicks && runner.step(); ++k) {
    }
    const auto r = runner.finish();
    EXPECT_NE(r.failure_cause, "collision") << "seed " << seed << ": " << r.failure_detail;
    EXPECT_GE(r.min_pair_distance, s.indoor.d_c) << "seed " << seed;
  }
}

TEST(IndoorRun, RejectsOutdoorScenario) {
  EXPECT_THROW(run_indoor(swarmnav::scenario::indoor_sim_config(swarmnav::scenario::default_outdoor_scenario()), {}),
               std::invalid_argument);
}

// ---- parallel perception == the world's perception ----

TEST(IndoorParallelPerception, EqualsTheWorldsPerceptionOnRandomSwarms) {
  const auto map = swarmnav::sim::building();
  const swarmnav::sim::Sensor sensor(map, swarmnav::sim::SensingParams{});
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ux(0.2, 29.8), uy(0.2, 19.8);
  constexpr int kConfigs = 20, kAgents = 600;
  for (int c = 0; c < kConfigs; ++c) {
    std::vector<swarmnav::core::AgentId> ids;
    std::vector<Vec2> r;
    std::vector<char> alive;
    for (int i = 0; i < kAgents; ++i) {
      ids.push_back(static_cast<swarmnav::core::AgentId>(kAgents - i));  // ids not in index order
      r.emplace_back(ux(rng), uy(rng));
      alive.push_back(i % 17 != 0);  // some dead agents
    }
    std::vector<swarmnav::core::Perception> ref, par;
    sensor.perceive_all(ids, r, &alive, 7, ref);
    swarmnav::sim::perceive_all_parallel(sensor, ids, r, &alive, 7, 2, par);
    ASSERT_EQ(ref.size(), par.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(ref[i].id, par[i].id);
      ASSERT_EQ(ref[i].tick, par[i].tick);
      ASSERT_EQ(ref[i].has_obstacle, par[i].has_obstacle) << "config " << c << " agent " << i;
      ASSERT_EQ(ref[i].obstacle_rel, par[i].obstacle_rel);
      ASSERT_EQ(ref[i].agents.size(), par[i].agents.size()) << "config " << c << " agent " << i;
      for (std::size_t k = 0; k < ref[i].agents.size(); ++k) {
        ASSERT_EQ(ref[i].agents[k].id, par[i].agents[k].id);
        ASSERT_EQ(ref[i].agents[k].r_rel, par[i].agents[k].r_rel);
      }
    }
  }
}

// ---- path fillet (the leader's path generation) ----

TEST(IndoorPathFillet, KeepsEndpointsAndLimitsEveryTurn) {
  constexpr double kRadius = 0.4, kMaxTurnDeg = 10.0;
  const std::vector<Vec2> path = {Vec2(-4, 0), Vec2(0, 0), Vec2(5, 0), Vec2(5, 5), Vec2(5, 9)};
  const auto f = swarmnav::agent::fillet_path(path, kRadius, kMaxTurnDeg);
  EXPECT_EQ(f.front(), path.front());
  EXPECT_EQ(f.back(), path.back());
  for (std::size_t k = 1; k + 1 < f.size(); ++k) {
    const Vec2 a = (f[k] - f[k - 1]).normalized(), b = (f[k + 1] - f[k]).normalized();
    const double turn = std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b)) * 180.0 / M_PI;
    EXPECT_LE(turn, kMaxTurnDeg + 1e-9) << "at point " << k;
  }
}

TEST(IndoorPathFillet, ArcStaysWithinRadiusOfTheCorner) {
  constexpr double kRadius = 0.4;
  const Vec2 corner(5, 0);
  const auto f = swarmnav::agent::fillet_path({Vec2(0, 0), corner, Vec2(5, 5)}, kRadius);
  for (const auto& p : f) {
    if ((p - corner).norm() > 1.0) continue;  // the endpoints
    EXPECT_LE((p - corner).norm(), kRadius + 1e-9);
    EXPECT_LE(p.x(), corner.x() + 1e-12);  // on the inner side: never past the outer legs
    EXPECT_GE(p.y(), corner.y() - 1e-12);
  }
}

TEST(IndoorPathFillet, StraightPathIsUnchanged) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  EXPECT_EQ(swarmnav::agent::fillet_path(path, 0.4), path);
}

TEST(IndoorPathFillet, RejectsBadRadius) {
  EXPECT_THROW(swarmnav::agent::fillet_path({Vec2(0, 0), Vec2(1, 0)}, 0.0), std::invalid_argument);
}

// ---- progress bar ----

TEST(Progress, EtaScalesElapsedByRemainingFraction) {
  constexpr double kElapsed = 10.0;
  EXPECT_DOUBLE_EQ(swarmnav::tools::Progress::eta_seconds(kElapsed, 25, 100), 30.0);
  EXPECT_EQ(swarmnav::tools::Progress::eta_seconds(kElapsed, 100, 100), 0.0);
  EXPECT_LT(swarmnav::tools::Progress::eta_seconds(kElapsed, 0, 100), 0.0);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(swarmnav::tools::Progress::format_duration(12.34), "12.3s");
  EXPECT_EQ(swarmnav::tools::Progress::format_duration(65.0), "1m05s");
  EXPECT_EQ(swarmnav::tools::Progress::format_duration(3725.0), "1h02m");
}

TEST(Progress, NonTerminalPrintsAboutOneLinePerTenPercent) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    swarmnav::tools::Progress p("work", 1000, true, f);
    for (int i = 0; i < 1000; ++i) p.advance();
  }
  std::rewind(f);
  int lines = 0;
  for (int c; (c = std::fgetc(f)) != EOF;) lines += c == '\n';
  std::fclose(f);
  EXPECT_GE(lines, 10);  // 0 %, 10 %, ..., 90 % and the final line
  EXPECT_LE(lines, 12);
}

// ---- study options for the choices the thesis leaves open (docs/FIDELITY.md "Indoor studies") ----

TEST(StudyCli, PathOffsetOfTheMapsDefaultReproducesTheMapsOwnPath) {
  // --path-offset hands the leader the built-in map's path with that offset as waypoints; with the
  // map's own default offset the runs are identical to the runs without the option.
  const fs::path a = temp_dir("offset_none"), b = temp_dir("offset_default");
  const std::string common = "study corridor --shape straight,L --widths 0.8 --runs 2 --quiet --threads 1 --out ";
  char off[32];
  std::snprintf(off, sizeof off, "%.17g", swarmnav::sim::default_corridor_path_offset(0.8));
  ASSERT_EQ(swarmnav::testing::run_swarmnav(common + a.string()).exit_code, 0);
  ASSERT_EQ(swarmnav::testing::run_swarmnav(common + b.string() + " --path-offset " + off).exit_code, 0);
  // wall_seconds (last column) differs between runs; every other column must match.
  auto strip = [](const std::string& csv) {
    std::stringstream in(csv), out;
    for (std::string line; std::getline(in, line);) out << line.substr(0, line.rfind(',')) << "\n";
    return out.str();
  };
  EXPECT_EQ(strip(slurp(a / "runs.csv")), strip(slurp(b / "runs.csv")));
}

TEST(StudyCli, PathOffsetOfHalfTheWidthIsRejected) {
  const auto r = swarmnav::testing::run_swarmnav("study corridor --widths 0.8 --runs 1 --quiet --path-offset 0.4");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--path-offset"), std::string::npos) << r.output;
}

TEST(StudyCli, UnknownBuildingLayoutIsRejected) {
  const auto r = swarmnav::testing::run_swarmnav("study building --runs 1 --quiet --layout lobby");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("lobby"), std::string::npos) << r.output;
}

TEST(StudyCli, ShapeBothRunsStraightAndL) {
  const fs::path d = temp_dir("shape_both");
  ASSERT_EQ(swarmnav::testing::run_swarmnav("study corridor --shape both --widths 0.8 --runs 1 --quiet --threads 1 "
                                            "--out " +
                                            d.string())
                .exit_code,
            0);
  const std::string csv = slurp(d / "runs.csv");
  EXPECT_NE(csv.find("\nstraight,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nL,"), std::string::npos) << csv;
}

TEST(StudyCli, LeafCompactnessIsWrittenToTheStudyJson) {
  const fs::path d = temp_dir("leaf_thesis");
  ASSERT_EQ(swarmnav::testing::run_swarmnav("study corridor --shape L --widths 0.9 --runs 1 --quiet --threads 1 "
                                            "--leaf-compactness thesis --out " +
                                            d.string())
                .exit_code,
            0);
  EXPECT_NE(slurp(d / "study.json").find("\"leaf_compactness\": \"thesis\""), std::string::npos);
}

TEST(StudyCli, UnknownLeafCompactnessIsRejected) {
  const auto r =
      swarmnav::testing::run_swarmnav("study corridor --widths 0.8 --runs 1 --quiet --leaf-compactness repel");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--leaf-compactness 'repel'"), std::string::npos) << r.output;
}
