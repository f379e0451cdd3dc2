#pragma once
// Synthetic run and study folders in exactly the documented format (docs/RUN-FOLDER.md,
// docs/REPORT.md), for the report tests. The motion is simple and known in closed form so tests
// can compare the report's metrics with hand-computed values.
#include "swarmnav/agent/formation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace swarmnav::testing {

struct SyntheticRun {
  std::string mode = "outdoor";  ///< outdoor | indoor
  int agents = 5;                ///< N
  int ticks = 300;               ///< number of ticks written
  double Ts = 0.1;               ///< s
  double spacing = 5.0;          ///< m, east spacing of the line of agents (outdoor) / 0.5 m indoor
  int fail_id = -1;              ///< agent that stops writing rows at fail_tick (-1: none)
  int fail_tick = 0;
  bool edges = true;    ///< indoor: write edges.csv (consecutive agents)
  bool targets = true;  ///< write the followers' targets tn,te,td (else empty)
};

inline std::string num(double x) {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Agents i = 0..N-1 (ids 10+i) on a line along east, spaced `spacing`, the whole swarm moving north
// at speed 0.5 m/s (outdoor, altitude 4 m) or 0.2 m/s (indoor, in a corridor of half-width 1 m).
// Leader: id 10 (state LEAD). Outdoors the followers are FORM for the first third of the ticks,
// then FLOW, placed exactly at the leader + formation offset h_i (make_formation with
// d_r = spacing); their targets are +0.3 m north of their true position, so the tracking error
// is exactly 0.3 m.
inline void write_synthetic_run(const std::filesystem::path& dir, const SyntheticRun& s) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const bool indoor = s.mode == "indoor";
  const double speed = indoor ? 0.2 : 0.5, alt = indoor ? 0.0 : -4.0;
  nlohmann::json meta = {{"mode", s.mode}, {"clock", "lockstep"}, {"Ts", s.Ts}, {"leader", 10}};
  nlohmann::json ids = nlohmann::json::array(), homes = nlohmann::json::array();
  for (int i = 0; i < s.agents; ++i) ids.push_back(10 + i), homes.push_back({0.0, i * s.spacing, alt});
  meta["agents"] = ids;
  meta["homes"] = homes;
  const double length = speed * s.Ts * s.ticks;
  meta["waypoints"] = nlohmann::json::array({{0.0, 0.0, alt}, {length, 0.0, alt}});
  if (indoor) {
    const double half = 0.5 * s.spacing * (s.agents - 1) + 1.0, mid = 0.5 * s.spacing * (s.agents - 1);
    meta["walls"] = nlohmann::json::array(
        {{-1.0, mid - half, length + 1.0, mid - half}, {-1.0, mid + half, length + 1.0, mid + half}});
    meta["d_c"] = 0.3, meta["d_o"] = 0.1, meta["d_n"] = 1.0;
  } else {
    meta["d_c"] = 1.65, meta["d_r"] = 5.0, meta["d_q"] = 0.55;
  }
  std::ofstream(dir / "meta.json") << meta.dump(2);
  std::ofstream(dir / "summary.json") << nlohmann::json{{"success", true}, {"min_pair_distance", s.spacing}}.dump(2);

  std::ofstream t(dir / "ticks.csv");
  t << "tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank\n";
  std::ofstream e(dir / "events.csv");
  e << "t,id,kind,detail\n";
  const auto formation = swarmnav::agent::make_formation(std::max(2, s.agents), s.spacing, 0.0);
  std::ofstream ed;
  if (indoor && s.edges) ed.open(dir / "edges.csv"), ed << "tick,i,j\n";
  for (int k = 0; k < s.ticks; ++k) {
    const double time = k * s.Ts, n = speed * time;
    for (int i = 0; i < s.agents; ++i) {
      const int id = 10 + i;
      if (id == s.fail_id && k >= s.fail_tick) continue;
      std::string state = i == 0 ? "LEAD" : indoor ? "FOLLOW" : (k < s.ticks / 3 ? "FORM" : "FLOW");
      double north = n, east = i * s.spacing;
      if (state == "FLOW") north += formation.offsets[i - 1].r_o.x(), east = formation.offsets[i - 1].r_o.y();
      t << k << ',' << num(time) << ',' << id << ',' << state << ",1," << num(north) << ',' << num(east) << ','
        << num(alt) << ',' << num(speed) << ",0,0,0,0,0,";
      if (i == 0 || !s.targets) t << ",,,";
      else t << num(north + 0.3) << ',' << num(east) << ',' << num(alt) << ',';
      t << (indoor ? i : -1) << '\n';
      if (indoor && s.edges && i + 1 < s.agents && !(10 + i + 1 == s.fail_id && k >= s.fail_tick))
        ed << k << ',' << id << ',' << id + 1 << '\n';
    }
    if (k == s.ticks / 3) e << num(time) << ",-1,formation,\"reached, all slots\"\n";
    if (s.fail_id >= 0 && k == s.fail_tick) e << num(time) << ',' << s.fail_id << ",failure,killed\n";
  }
}

// runs.csv of a corridor study (Fig 5.13): for each shape and width, `per` runs of which
// `successes(shape, width)` succeed.
template <class F>
inline void write_synthetic_study(const std::filesystem::path& dir, const std::vector<double>& widths, int per,
                                  F successes) {
  std::filesystem::create_directories(dir);
  std::ofstream r(dir / "runs.csv");
  r << "shape,seed,width,success,failure cause,time,min pair distance,min wall distance,max rank\n";
  for (const char* shape : {"straight", "L"})
    for (double w : widths)
      for (int seed = 0; seed < per; ++seed) {
        const bool ok = seed < successes(std::string(shape), w);
        r << shape << ',' << seed << ',' << num(w) << ',' << (ok ? 1 : 0) << ',' << (ok ? "" : "disconnected")
          << ",42.5,0.31,0.12," << (ok ? 20 : 30) << '\n';
      }
  std::ofstream(dir / "study.json") << nlohmann::json{{"N", 30}, {"length", 10.0}}.dump(2);
}

// sweep.csv: tau_com x loss grid, `per` seeds each; success iff tau_com * (1 + 10 loss) < 0.5.
inline void write_synthetic_sweep(const std::filesystem::path& dir, int per) {
  std::filesystem::create_directories(dir);
  std::ofstream s(dir / "sweep.csv");
  s << "tau_com,loss,seed,success,min_pair_distance,time\n";
  for (double tau : {0.1, 0.2, 0.3, 0.4})
    for (double loss : {0.0, 0.1, 0.2})
      for (int seed = 0; seed < per; ++seed)
        s << num(tau) << ',' << num(loss) << ',' << seed << ',' << (tau * (1 + 10 * loss) < 0.5 ? 1 : 0) << ','
          << num(2.0 - tau) << ',' << num(100 + seed) << '\n';
}

}  // namespace swarmnav::testing
