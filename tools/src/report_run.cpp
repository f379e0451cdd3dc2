// The JSON embedded in the report of one run: animation frames, per-agent state series, swarm
// metric series and the figure layout (thesis Figs 4.17-4.24 outdoors, 5.14-5.17 indoors).
#include "swarmnav/tools/report.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace swarmnav::tools::report {
namespace {

// Rounds x to a multiple of `quantum` so the JSON prints short numbers (nlohmann writes the
// shortest round-trip form; dividing by the exact integer 1/quantum gives the double nearest the
// decimal, so 0.2 prints as 0.2); non-finite numbers become null.
nlohmann::json q(double x, double quantum) {
  if (!std::isfinite(x)) return nullptr;
  const double scale = std::round(1.0 / quantum);
  return std::round(x * scale) / scale;
}

std::size_t ceil_div(std::size_t a, std::size_t b) { return (a + b - 1) / b; }

nlohmann::json line(const std::string& label, const std::vector<std::string>& keys, const char* style = "solid") {
  return {{"label", label}, {"series", keys}, {"style", style}};
}

}  // namespace

void ReportLimits::validate() const {
  auto check = [](const char* field, std::size_t v, std::size_t lo) {
    if (v < lo)
      throw std::invalid_argument(std::string("ReportLimits.") + field + " = " + std::to_string(v) +
                                  ", must be >= " + std::to_string(lo));
  };
  check("max_frames", max_frames, 2);
  check("max_agent_frames", max_agent_frames, 2);
  check("max_series_points", max_series_points, 2);
  check("max_agent_series_points", max_agent_series_points, 2);
}

nlohmann::json run_report_data(const RunData& run, const ReportLimits& limits) {
  limits.validate();
  const bool indoor = run.meta.value("mode", std::string("outdoor")) == "indoor";
  const std::size_t T = run.ticks.size();
  const std::size_t N = std::max<std::size_t>(1, run.ids.size());
  // Indoor inputs are metres per step (~0.02 m): keep finer quanta there.
  const double q_r = indoor ? 1e-4 : 1e-3, q_v = 1e-4, q_u = indoor ? 1e-6 : 1e-4, q_m = 1e-4;

  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < run.ids.size(); ++i) index[run.ids[i]] = i;

  nlohmann::json data;
  data["kind"] = "run";
  data["mode"] = indoor ? "indoor" : "outdoor";
  data["meta"] = run.meta;
  // Parameters the viewer uses (agent size), wherever meta.json keeps them.
  data["params"] = {{"d_q", meta_param(run.meta, "d_q", indoor ? 0.0 : 0.55)},
                    {"d_c", meta_param(run.meta, "d_c", indoor ? 0.3 : 1.65)}};
  data["summary"] = run.summary;
  data["warnings"] = run.warnings;
  data["ids"] = run.ids;
  data["ticks_total"] = T;
  data["t_end"] = T ? q(run.tick_times.back(), 1e-6) : nlohmann::json(0.0);

  // Task states in order of first appearance; frames store one character per agent and frame.
  std::vector<std::string> states;
  std::unordered_map<std::string, char> state_code;
  for (const auto& tick : run.ticks)
    for (const auto& row : tick)
      if (!state_code.count(row.state)) {
        state_code[row.state] = static_cast<char>('a' + states.size());
        states.push_back(row.state);
      }
  data["states"] = states;

  // Animation frames: every `stride`-th tick (and always the last one).
  const std::size_t stride =
      std::max<std::size_t>({1, ceil_div(T, limits.max_frames), ceil_div(T * N, limits.max_agent_frames)});
  std::vector<std::size_t> frames;
  for (std::size_t k = 0; k < T; k += stride) frames.push_back(k);
  if (T && frames.back() != T - 1) frames.push_back(T - 1);
  const bool with_targets = frames.size() * N <= limits.max_target_agent_frames;
  data["frames"] = {{"stride", stride}, {"with_targets", with_targets}};
  {
    nlohmann::json ft = nlohmann::json::array(), fk = nlohmann::json::array();
    for (auto k : frames) ft.push_back(q(run.tick_times[k], 1e-6)), fk.push_back(run.tick_numbers[k]);
    data["frames"]["t"] = std::move(ft);
    data["frames"]["tick"] = std::move(fk);
  }
  const std::size_t F = frames.size();
  std::vector<nlohmann::json> fn(N, nlohmann::json::array()), fe(N, nlohmann::json::array()),
      ftn(N, nlohmann::json::array()), fte(N, nlohmann::json::array()), frk(N, nlohmann::json::array());
  std::vector<std::string> fst(N, std::string(F, '.')), fal(N, std::string(F, '.'));
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t f = 0; f < F; ++f) {
      fn[i].push_back(nullptr), fe[i].push_back(nullptr);
      if (with_targets) ftn[i].push_back(nullptr), fte[i].push_back(nullptr);
      if (indoor) frk[i].push_back(nullptr);
    }
  nlohmann::json frame_edges = nlohmann::json::array();
  for (std::size_t f = 0; f < F; ++f) {
    const std::size_t k = frames[f];
    for (const auto& row : run.ticks[k]) {
      const std::size_t i = index.at(row.id);
      fn[i][f] = q(row.r_o[0], q_r), fe[i][f] = q(row.r_o[1], q_r);
      if (with_targets) ftn[i][f] = q(row.tgt_o[0], q_r), fte[i][f] = q(row.tgt_o[1], q_r);
      if (indoor) frk[i][f] = row.rank;
      fst[i][f] = state_code.at(row.state);
      fal[i][f] = row.alive ? '1' : '0';
    }
    if (run.has_edges) {
      nlohmann::json flat = nlohmann::json::array();
      for (const auto& [a, b] : run.edges[k]) {
        auto ia = index.find(a), ib = index.find(b);
        if (ia != index.end() && ib != index.end()) flat.push_back(ia->second), flat.push_back(ib->second);
      }
      frame_edges.push_back(std::move(flat));
    }
  }
  nlohmann::json agents = nlohmann::json::array();
  for (std::size_t i = 0; i < N && i < run.ids.size(); ++i) {
    nlohmann::json a = {
        {"id", run.ids[i]}, {"n", std::move(fn[i])}, {"e", std::move(fe[i])}, {"st", fst[i]}, {"alive", fal[i]}};
    if (with_targets) a["tn"] = std::move(ftn[i]), a["te"] = std::move(fte[i]);
    if (indoor) a["rank"] = std::move(frk[i]);
    agents.push_back(std::move(a));
  }
  data["agents"] = std::move(agents);
  if (run.has_edges) data["edges"] = std::move(frame_edges);

  // Per-agent state series (Figs 4.17-4.19: position, velocity, command of one agent).
  const std::size_t astride = std::max<std::size_t>(
      {1, ceil_div(T, limits.max_series_points), ceil_div(T * N, limits.max_agent_series_points)});
  std::vector<std::size_t> aticks;
  for (std::size_t k = 0; k < T; k += astride) aticks.push_back(k);
  if (T && aticks.back() != T - 1) aticks.push_back(T - 1);
  {
    nlohmann::json at = nlohmann::json::array();
    for (auto k : aticks) at.push_back(q(run.tick_times[k], 1e-6));
    const char* comp[9] = {"rn", "re", "rd", "vn", "ve", "vd", "un", "ue", "ud"};
    const double quanta[3] = {q_r, q_v, q_u};
    std::vector<std::array<nlohmann::json, 9>> cols(run.ids.size());
    for (auto& c : cols)
      for (auto& arr : c) arr = nlohmann::json::array();
    for (std::size_t s = 0; s < aticks.size(); ++s) {
      for (auto& c : cols)
        for (auto& arr : c) arr.push_back(nullptr);
      for (const auto& row : run.ticks[aticks[s]]) {
        auto& c = cols[index.at(row.id)];
        for (int x = 0; x < 3; ++x) {
          c[x][s] = q(row.r_o[x], quanta[0]);
          c[3 + x][s] = q(row.v_o[x], quanta[1]);
          c[6 + x][s] = q(row.u_o[x], quanta[2]);
        }
      }
    }
    nlohmann::json list = nlohmann::json::array();
    for (auto& c : cols) {
      nlohmann::json a;
      for (int x = 0; x < 9; ++x) a[comp[x]] = std::move(c[x]);
      list.push_back(std::move(a));
    }
    // Quadrotor runs: attitude (deg), thrust (N) and rotor speeds (rad/s) at the same ticks.
    if (run.has_vehicle) {
      const char* vkey[8] = {"roll", "pitch", "yaw", "thrust", "w1", "w2", "w3", "w4"};
      const double vq[8] = {1e-3, 1e-3, 1e-3, 1e-4, 1e-2, 1e-2, 1e-2, 1e-2};
      constexpr double kDeg = 180.0 / 3.14159265358979323846;
      for (auto& a : list)
        for (const char* k : vkey) a[k] = nlohmann::json::array();
      for (std::size_t s = 0; s < aticks.size(); ++s) {
        for (auto& a : list)
          for (const char* k : vkey) a[k].push_back(nullptr);
        for (const auto& row : run.ticks[aticks[s]]) {
          auto& a = list[index.at(row.id)];
          const double v[8] = {row.roll * kDeg, row.pitch * kDeg, row.yaw * kDeg, row.thrust,
                               row.rotor[0],    row.rotor[1],     row.rotor[2],   row.rotor[3]};
          for (int x = 0; x < 8; ++x) a[vkey[x]][s] = q(v[x], vq[x]);
        }
      }
    }
    data["agent_series"] = {{"stride", astride}, {"t", std::move(at)}, {"agents", std::move(list)}};
  }

  // Swarm metrics at full resolution, then bucketed to max_series_points.
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& s : run_metrics(run)) {
    auto [t, v] = downsample(run.tick_times, s.values, s.agg, limits.max_series_points);
    nlohmann::json jt = nlohmann::json::array(), jv = nlohmann::json::array();
    for (double x : t) jt.push_back(q(x, 1e-6));
    for (double x : v) jv.push_back(q(x, q_m));
    const char* agg = s.agg == Series::Agg::Min ? "min" : s.agg == Series::Agg::Max ? "max" : "mean";
    metrics[s.key] = {{"label", s.label}, {"unit", s.unit}, {"agg", agg}, {"t", jt}, {"v", jv}};
  }
  data["metrics"] = std::move(metrics);

  // Figure layout: "agent" figures take the leader and the selected follower from agent_series;
  // "metric" figures plot metric series, with reference lines from the thesis.
  auto meta_num = [&](const char* key, double fallback) { return meta_param(run.meta, key, fallback); };
  nlohmann::json figs = nlohmann::json::array();
  const std::string u_unit = indoor ? "m/step" : "m/s²";
  figs.push_back(
      {{"id", "position"},
       {"title", indoor ? "Position of the leader and a follower" : "Fig 4.17 Position of the leader and a follower"},
       {"type", "agent"},
       {"quantity", "r"},
       {"unit", "m"}});
  figs.push_back(
      {{"id", "velocity"},
       {"title", indoor ? "Velocity of the leader and a follower" : "Fig 4.18 Velocity of the leader and a follower"},
       {"type", "agent"},
       {"quantity", "v"},
       {"unit", "m/s"}});
  figs.push_back(
      {{"id", "command"},
       {"title", indoor ? "Input of the leader and a follower" : "Fig 4.19 Command input of the leader and a follower"},
       {"type", "agent"},
       {"quantity", "u"},
       {"unit", u_unit}});
  if (run.has_vehicle) {
    figs.push_back({{"id", "attitude"},
                    {"title", "Attitude of the leader and a follower (rigid-body quadrotor, ZYX angles 3.2)"},
                    {"type", "agent"},
                    {"quantity", "attitude"},
                    {"keys", {"roll", "pitch", "yaw"}},
                    {"unit", "deg"}});
    figs.push_back({{"id", "thrust"},
                    {"title", "Total thrust of the leader and a follower (3.13)"},
                    {"type", "agent"},
                    {"quantity", "thrust"},
                    {"keys", {"thrust"}},
                    {"unit", "N"}});
    figs.push_back({{"id", "rotors"},
                    {"title", "Rotor speeds w1..w4 of the selected follower (3.12 numbering)"},
                    {"type", "agent_keys"},
                    {"keys", {"w1", "w2", "w3", "w4"}},
                    {"unit", "rad/s"}});
  }
  if (!indoor) {
    const double d_r = meta_num("d_r", 5.0), d_c = meta_num("d_c", 1.65);
    figs.push_back(
        {{"id", "nbr_mean"},
         {"title", "Fig 4.21 Average neighbours distance"},
         {"type", "metric"},
         {"unit", "m"},
         {"lines",
          {line("mean over agents", {"nbr_dist_mean"}), line("lowest agent", {"nbr_dist_min"}, "thin"),
           line("highest agent", {"nbr_dist_max"}, "thin")}},
         {"refs",
          {{{"label", "d_r"}, {"y", d_r}}, {{"label", "4.2 m"}, {"y", 4.2}}, {{"label", "5.8 m"}, {"y", 5.8}}}}});
    figs.push_back({{"id", "nbr_min"},
                    {"title", "Fig 4.22 Minimal neighbours distance"},
                    {"type", "metric"},
                    {"unit", "m"},
                    {"lines", {line("minimum inter-agent distance", {"min_pair_distance"})}},
                    {"refs", {{{"label", "d_c"}, {"y", d_c}}}}});
    figs.push_back({{"id", "delay"},
                    {"title", "Fig 4.23 Following delay: north command of the leader and the follower (drag to zoom)"},
                    {"type", "agent_pair"},
                    {"quantity", "u"},
                    {"component", 0},
                    {"unit", u_unit}});
    figs.push_back({{"id", "tracking"},
                    {"title", "Fig 4.24 Average tracking error"},
                    {"type", "metric"},
                    {"unit", "m"},
                    {"lines",
                     {line("mean over following agents", {"tracking_error_mean"}),
                      line("worst following agent", {"tracking_error_max"}, "thin")}},
                    {"refs", {{{"label", "0.8 m"}, {"y", 0.8}}}}});
  } else {
    const double d_c = meta_num("d_c", 0.3), d_o = meta_num("d_o", 0.1), d_n = meta_num("d_n", 1.0);
    figs.push_back({{"id", "nbr_dist"},
                    {"title", "Fig 5.14 Average neighbours distance"},
                    {"type", "metric"},
                    {"unit", "m"},
                    {"lines",
                     {line("mean edge length of G_sigma", {"edge_len_mean"}),
                      line("shortest edge", {"edge_len_min"}, "thin"), line("longest edge", {"edge_len_max"}, "thin"),
                      line("minimum inter-agent distance", {"min_pair_distance"}, "dash")}},
                    {"refs", {{{"label", "d_c"}, {"y", d_c}}, {{"label", "d_n"}, {"y", d_n}}}}});
    figs.push_back(
        {{"id", "wall_dist"},
         {"title", "Fig 5.15 Distance from closest obstacle"},
         {"type", "metric"},
         {"unit", "m"},
         {"lines", {line("closest agent", {"wall_dist_min"}), line("mean over agents", {"wall_dist_mean"}, "thin")}},
         {"refs", {{{"label", "d_o"}, {"y", d_o}}}}});
    figs.push_back({{"id", "rank"},
                    {"title", "Fig 5.16 Maximum rank"},
                    {"type", "metric"},
                    {"unit", ""},
                    {"lines", {line("max rank", {"rank_max"})}},
                    {"refs", {{{"label", "N"}, {"y", static_cast<double>(run.ids.size())}}}}});
    figs.push_back({{"id", "nbr_count"},
                    {"title", "Fig 5.17 Average number of neighbours"},
                    {"type", "metric"},
                    {"unit", ""},
                    {"lines", {line("mean", {"nbr_count_mean"}), line("fewest", {"nbr_count_min"}, "thin")}},
                    {"refs", {{{"label", "6"}, {"y", 6.0}}}}});
  }
  figs.push_back({{"id", "live"},
                  {"title", "Live agents"},
                  {"type", "metric"},
                  {"unit", ""},
                  {"lines", {line("live agents", {"live_agents"})}},
                  {"refs", nlohmann::json::array()}});
  data["figures"] = std::move(figs);

  // Fig 4.23: the command lag of every follower behind the leader (cross-correlation).
  nlohmann::json delays = nlohmann::json::array();
  for (const auto& d : following_delays(run))
    delays.push_back(
        {{"id", d.id}, {"lag", q(d.lag, 1e-6)}, {"correlation", q(d.correlation, 1e-4)}, {"samples", d.samples}});
  data["delays"] = std::move(delays);

  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : run.events) ev.push_back({q(e.t, 1e-6), e.id, e.kind, e.detail});
  data["events"] = std::move(ev);
  return data;
}

}  // namespace swarmnav::tools::report
