// Unit tests of `swarmnav report`: the page is self-contained (nothing fetched, data inline), the
// embedded data and the plotted metrics are what the run folder says, downsampling keeps bounds.
#include "swarmnav/tools/report.hpp"
#include "swarmnav/tools/sweep.hpp"

#include "report_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>

namespace fs = std::filesystem;
namespace rp = swarmnav::tools::report;
using swarmnav::testing::SyntheticRun;
using swarmnav::testing::write_synthetic_run;
using swarmnav::testing::write_synthetic_study;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("swarmnav_report_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The JSON of <script type="application/json" id="swarmnav-data">.
nlohmann::json embedded_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"swarmnav-data\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

constexpr double kSpacing = 5.0;      // m, east spacing of the synthetic outdoor line
constexpr double kTrackOffset = 0.3;  // m, synthetic target offset (tracking error)
constexpr int kAgents = 5;
constexpr int kTicks = 90;

}  // namespace

// No element that loads anything and no URL but the SVG namespace name.
void expect_self_contained(const std::string& html) {
  // No element that loads anything: no src/href attribute, no link/img/iframe, no CSS import/url().
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(\s(src|href)\s*=)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<(link|img|iframe|object|embed)\b)", std::regex::icase)));
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(url\(\s*[^#\s])")));
  EXPECT_EQ(html.find("fetch("), std::string::npos);
  EXPECT_EQ(html.find("XMLHttpRequest"), std::string::npos);
  EXPECT_EQ(html.find("import("), std::string::npos);
  // The only URL is the SVG namespace name written into exported SVG files (never fetched).
  const std::regex url(R"(https?://[^\s"'<>)]*)", std::regex::icase);
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator(); ++it)
    EXPECT_EQ(it->str(), "http://www.w3.org/2000/svg");
  // Every <script> is inline.
  const std::regex script(R"(<script\b[^>]*>)", std::regex::icase);
  int scripts = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), script); it != std::sregex_iterator(); ++it) {
    ++scripts;
    EXPECT_EQ(it->str().find("src"), std::string::npos) << it->str();
  }
  EXPECT_EQ(scripts, 2);  // the data and the viewer
}

TEST(ReportHtml, RunReportFetchesNothing) {
  const auto dir = scratch("selfcontained");
  write_synthetic_run(dir, SyntheticRun{});
  expect_self_contained(rp::report_html(dir));
}

TEST(ReportHtml, IndoorStudyAndControllerReportsFetchNothing) {
  const auto indoor = scratch("selfcontained_indoor");
  SyntheticRun s;
  s.mode = "indoor", s.spacing = 0.5, s.Ts = 0.01;
  write_synthetic_run(indoor, s);
  expect_self_contained(rp::report_html(indoor));
  const auto study = scratch("selfcontained_study");
  write_synthetic_study(study, {0.5, 0.9}, 3, [](const std::string&, double w) { return w > 0.7 ? 3 : 1; });
  swarmnav::testing::write_synthetic_sweep(study, 2);
  expect_self_contained(rp::report_html(study));
  expect_self_contained(rp::render_html(rp::controllers_report_data()));
}

TEST(ReportHtml, RunDataIsEmbedded) {
  const auto dir = scratch("embedded");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks;
  write_synthetic_run(dir, s);
  const auto data = embedded_data(rp::report_html(dir));
  EXPECT_EQ(data["kind"], "run");
  EXPECT_EQ(data["mode"], "outdoor");
  ASSERT_EQ(data["agents"].size(), static_cast<std::size_t>(kAgents));
  EXPECT_EQ(data["frames"]["t"].size(), static_cast<std::size_t>(kTicks));
  // Agent 13 (index 3) at tick 10: north = 0.5 m/s * 1.0 s, east = 3 spacings.
  EXPECT_EQ(data["agents"][3]["id"], 13);
  EXPECT_NEAR(data["agents"][3]["n"][10].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(data["agents"][3]["e"][10].get<double>(), 3 * kSpacing, 1e-9);
  EXPECT_EQ(data["meta"]["leader"], 10);
  EXPECT_EQ(data["events"].size(), 1u);
  EXPECT_EQ(data["events"][0][3], "reached, all slots");  // quoted CSV field with a comma
}

TEST(ReportHtml, DataCannotCloseItsScriptElement) {
  const auto dir = scratch("escape");
  write_synthetic_run(dir, SyntheticRun{});
  const std::string evil = "</script><script>alert(1)</script>";
  std::ofstream(dir / "events.csv", std::ios::app) << "1.0,10,note,\"" << evil << "\"\n";
  const std::string html = rp::report_html(dir);
  EXPECT_EQ(html.find(evil), std::string::npos);
  const auto data = embedded_data(html);
  EXPECT_EQ(data["events"].back()[3], evil);
}

TEST(ReportMetrics, OutdoorNeighbourDistanceOfALineIsTheSpacing) {
  const auto dir = scratch("outdoor_nbr");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks, s.spacing = kSpacing;
  write_synthetic_run(dir, s);
  const auto run = rp::load_run(dir);
  int checked = 0;
  for (const auto& m : rp::run_metrics(run)) {
    if (m.key == "min_pair_distance") {
      ++checked;
      for (double v : m.values) EXPECT_NEAR(v, kSpacing, 1e-9);
    }
    if (m.key != "nbr_dist_mean" && m.key != "nbr_dist_min" && m.key != "nbr_dist_max") continue;
    ++checked;
    // The formation graph exists once followers are in formation (FLOW from tick kTicks/3).
    for (int k = 0; k < kTicks; ++k) {
      if (k < kTicks / 3) EXPECT_TRUE(std::isnan(m.values[k])) << m.key << " FORM tick " << k;
      else EXPECT_NEAR(m.values[k], kSpacing, 1e-9) << m.key << " tick " << k;
    }
  }
  EXPECT_EQ(checked, 4);
}

TEST(ReportMetrics, TrackingErrorIsDefinedOnlyWhileFollowing) {
  const auto dir = scratch("tracking");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks;
  write_synthetic_run(dir, s);
  const auto run = rp::load_run(dir);
  const auto metrics = rp::run_metrics(run);
  const auto it = std::find_if(metrics.begin(), metrics.end(), [](auto& m) { return m.key == "tracking_error_mean"; });
  ASSERT_NE(it, metrics.end());
  for (int k = 0; k < kTicks; ++k) {
    if (k < kTicks / 3) EXPECT_TRUE(std::isnan(it->values[k])) << "FORM tick " << k;
    else EXPECT_NEAR(it->values[k], kTrackOffset, 1e-9) << "FLOW tick " << k;
  }
}

TEST(ReportMetrics, TrackingErrorWithoutTargetsUsesTheFormationSlot) {
  const auto dir = scratch("tracking_slots");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks, s.targets = false;
  write_synthetic_run(dir, s);
  const auto metrics = rp::run_metrics(rp::load_run(dir));
  const auto it = std::find_if(metrics.begin(), metrics.end(), [](auto& m) { return m.key == "tracking_error_max"; });
  ASSERT_NE(it, metrics.end());
  // The fixture places FLOW followers exactly at leader + h_i: zero error at every FLOW tick.
  for (int k = kTicks / 3; k < kTicks; ++k) EXPECT_NEAR(it->values[k], 0.0, 1e-9) << k;
}

TEST(ReportMetrics, FailedAgentLeavesTheLiveCount) {
  const auto dir = scratch("failed");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = kTicks, s.fail_id = 12, s.fail_tick = 40;
  write_synthetic_run(dir, s);
  const auto metrics = rp::run_metrics(rp::load_run(dir));
  const auto it = std::find_if(metrics.begin(), metrics.end(), [](auto& m) { return m.key == "live_agents"; });
  ASSERT_NE(it, metrics.end());
  EXPECT_EQ(it->values[39], kAgents);
  EXPECT_EQ(it->values[40], kAgents - 1);
}

TEST(ReportMetrics, IndoorGraphRankAndWallDistance) {
  constexpr double kIndoorSpacing = 0.5, kWallClearance = 1.0;  // fixture: walls 1 m outside the end agents
  const auto dir = scratch("indoor");
  SyntheticRun s;
  s.mode = "indoor", s.agents = kAgents, s.ticks = kTicks, s.spacing = kIndoorSpacing, s.Ts = 0.01;
  write_synthetic_run(dir, s);
  const auto metrics = rp::run_metrics(rp::load_run(dir));
  auto get = [&](const std::string& key) -> const rp::Series& {
    return *std::find_if(metrics.begin(), metrics.end(), [&](auto& m) { return m.key == key; });
  };
  for (int k = 0; k < kTicks; ++k) {
    EXPECT_NEAR(get("edge_len_mean").values[k], kIndoorSpacing, 1e-9);
    EXPECT_NEAR(get("nbr_count_mean").values[k], 2.0 * (kAgents - 1) / kAgents, 1e-12);  // a path graph
    EXPECT_EQ(get("nbr_count_min").values[k], 1.0);
    EXPECT_EQ(get("rank_max").values[k], kAgents - 1);
    EXPECT_NEAR(get("wall_dist_min").values[k], kWallClearance, 1e-9);
    EXPECT_NEAR(get("min_pair_distance").values[k], kIndoorSpacing, 1e-9);
  }
}

TEST(ReportMetrics, IndoorWithoutEdgesUsesNeighbourDistance) {
  const auto dir = scratch("indoor_noedges");
  SyntheticRun s;
  s.mode = "indoor", s.agents = kAgents, s.ticks = 10, s.spacing = 0.5, s.Ts = 0.01, s.edges = false;
  write_synthetic_run(dir, s);
  const auto metrics = rp::run_metrics(rp::load_run(dir));
  const auto it = std::find_if(metrics.begin(), metrics.end(), [](auto& m) { return m.key == "nbr_count_mean"; });
  // d_n = 1 m: neighbours at 0.5 m (and 1.0 m is not < d_n), so again a path graph.
  EXPECT_NEAR(it->values[0], 2.0 * (kAgents - 1) / kAgents, 1e-12);
}

TEST(ReportDownsample, BucketsKeepTheExtremesAndTheMean) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (std::size_t n : {1u, 17u, 1000u, 4001u}) {
    for (std::size_t max_points : {2u, 10u, 333u, 5000u}) {
      std::vector<double> t(n), v(n);
      for (std::size_t i = 0; i < n; ++i) t[i] = 0.1 * i, v[i] = noise(rng);
      const auto [t_min, v_min] = rp::downsample(t, v, rp::Series::Agg::Min, max_points);
      const auto [t_max, v_max] = rp::downsample(t, v, rp::Series::Agg::Max, max_points);
      const auto [t_avg, v_avg] = rp::downsample(t, v, rp::Series::Agg::Mean, max_points);
      EXPECT_LE(v_min.size(), max_points);
      EXPECT_EQ(*std::min_element(v_min.begin(), v_min.end()), *std::min_element(v.begin(), v.end()));
      EXPECT_EQ(*std::max_element(v_max.begin(), v_max.end()), *std::max_element(v.begin(), v.end()));
      EXPECT_EQ(t_min.front(), t.front());
      for (std::size_t i = 1; i < t_avg.size(); ++i) EXPECT_GT(t_avg[i], t_avg[i - 1]);
      double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
      for (double x : v_avg) EXPECT_TRUE(x >= lo - 1e-12 && x <= hi + 1e-12);
    }
  }
}

TEST(ReportDownsample, BucketOfOnlyNaNStaysNaN) {
  const std::vector<double> t = {0, 1, 2, 3}, v = {NAN, NAN, 1.0, NAN};
  const auto [ot, ov] = rp::downsample(t, v, rp::Series::Agg::Min, 2);
  ASSERT_EQ(ov.size(), 2u);
  EXPECT_TRUE(std::isnan(ov[0]));
  EXPECT_EQ(ov[1], 1.0);
}

TEST(ReportGeometry, PointSegmentDistanceProperties) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const double n = u(rng), e = u(rng), n1 = u(rng), e1 = u(rng), n2 = u(rng), e2 = u(rng);
    const double d = rp::point_segment_distance(n, e, n1, e1, n2, e2);
    EXPECT_NEAR(d, rp::point_segment_distance(n, e, n2, e2, n1, e1), 1e-12);  // symmetric
    EXPECT_LE(d, std::hypot(n - n1, e - e1) + 1e-12);                         // <= endpoint distances
    EXPECT_LE(d, std::hypot(n - n2, e - e2) + 1e-12);
    const double len = std::hypot(n2 - n1, e2 - e1);
    const double line = std::abs((n2 - n1) * (e - e1) - (e2 - e1) * (n - n1)) / len;  // distance to the line
    EXPECT_GE(d, line - 1e-9);
    // A point of the segment is at distance 0.
    const double s = std::uniform_real_distribution<double>(0, 1)(rng);
    EXPECT_NEAR(rp::point_segment_distance(n1 + s * (n2 - n1), e1 + s * (e2 - e1), n1, e1, n2, e2), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(rp::point_segment_distance(3, 4, 0, 0, 0, 0), 5.0);  // degenerate segment
}

TEST(ReportLimits, AnimationStaysWithinTheBudget) {
  constexpr int kManyAgents = 40, kManyTicks = 500;
  const auto dir = scratch("budget");
  SyntheticRun s;
  s.agents = kManyAgents, s.ticks = kManyTicks;
  write_synthetic_run(dir, s);
  rp::ReportLimits lim;
  lim.max_agent_frames = 4000, lim.max_series_points = 100, lim.max_agent_series_points = 2000;
  const auto data = rp::run_report_data(rp::load_run(dir), lim);
  const std::size_t frames = data["frames"]["t"].size();
  EXPECT_LE((frames - 1) * kManyAgents, lim.max_agent_frames);  // the last tick is always kept
  EXPECT_EQ(data["frames"]["t"].back().get<double>(), data["t_end"].get<double>());
  EXPECT_LE(data["metrics"]["min_pair_distance"]["t"].size(), lim.max_series_points);
  EXPECT_LE((data["agent_series"]["t"].size() - 1) * kManyAgents, lim.max_agent_series_points);
  EXPECT_EQ(data["agents"][0]["st"].get<std::string>().size(), frames);
}

TEST(ReportLimits, InvalidLimitNamesTheField) {
  rp::ReportLimits lim;
  lim.max_frames = 1;
  try {
    lim.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_frames = 1"), std::string::npos) << e.what();
  }
}

TEST(ReportStudy, SuccessRateAgainstWidthPerShape) {
  const auto dir = scratch("study");
  const std::vector<double> widths = {0.5, 0.6, 0.7, 0.8, 0.9};
  constexpr int kPer = 30;
  write_synthetic_study(dir, widths, kPer, [](const std::string& shape, double w) {
    return w > 0.65 ? kPer : shape == "L" ? 3 : 6;
  });
  const auto html = rp::report_html(dir);
  const auto data = embedded_data(html);
  EXPECT_EQ(data["kind"], "study");
  EXPECT_EQ(data["runs_count"], 2 * widths.size() * kPer);
  const auto& fig = data["figures"][0];
  EXPECT_EQ(fig["id"], "success_width");
  ASSERT_EQ(fig["lines"].size(), 2u);
  for (const auto& line : fig["lines"]) {
    ASSERT_EQ(line["x"].size(), widths.size());
    const double low = line["label"] == "L" ? 10.0 : 20.0;  // 3/30 and 6/30
    EXPECT_NEAR(line["y"][0].get<double>(), low, 1e-9);
    EXPECT_NEAR(line["y"][4].get<double>(), 100.0, 1e-9);
  }
  EXPECT_EQ(data["runs_table"][0]["failure_causes"]["disconnected"], 27);  // L, 0.5 m: 30 - 3
  EXPECT_EQ(data["study"]["N"], 30);
}

TEST(ReportStudy, SweepHeatMapOfSuccess) {
  const auto dir = scratch("sweep");
  swarmnav::testing::write_synthetic_sweep(dir, 4);
  const auto data = rp::study_report_data(dir);
  const auto& fig = data["figures"][0];
  EXPECT_EQ(fig["type"], "heatmap");
  ASSERT_EQ(fig["x"].size(), 4u);  // tau_com
  ASSERT_EQ(fig["y"].size(), 3u);  // loss
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 4; ++i) {
      const double tau = fig["x"][i], loss = fig["y"][j];
      EXPECT_EQ(fig["z"][j][i].get<double>(), tau * (1 + 10 * loss) < 0.5 ? 100.0 : 0.0) << tau << " " << loss;
    }
  // The other numeric columns get a heat map each (seed is not a metric).
  EXPECT_EQ(data["figures"].size(), 3u);
}

constexpr int kFaultTrials = 4;
constexpr double kFaultLoss = 0.3;  // lossy enough that failover times differ between trials

TEST(ReportStudy, FaultCampaignTableFromFaultsCsvEqualsFaultsJson) {
  const auto dir = scratch("faults");
  const auto base = swarmnav::scenario::default_outdoor_scenario(8);
  swarmnav::tools::SweepOptions o;
  o.tau = {base.channel.tau_com};
  o.loss = {0.0, kFaultLoss};
  swarmnav::tools::FaultCampaign f;
  f.kind = swarmnav::tools::FaultKind::Leader;
  f.trials = kFaultTrials;
  o.fault = f;
  const auto rows = swarmnav::tools::run_sweep(base, o);
  swarmnav::tools::write_fault_csv(dir / "faults.csv", rows);
  const auto campaign = swarmnav::tools::fault_json(base, o, rows, 0.0);
  const auto data = embedded_data(rp::report_html(dir));
  EXPECT_EQ(data["kind"], "study");
  EXPECT_EQ(data["faults_count"], 2 * kFaultTrials);
  // Read back from the CSV, the table is the campaign's own (one aggregation, tools::fault_table).
  EXPECT_EQ(data["faults_table"], campaign["table"]);
  // One line per (tau_com, loss) cell, one point per trial, in fault-time order.
  const auto& fig = data["figures"][0];
  EXPECT_EQ(fig["id"], "faults_min_distance");
  ASSERT_EQ(fig["lines"].size(), 2u);
  for (const auto& line : fig["lines"]) {
    ASSERT_EQ(line["x"].size(), static_cast<std::size_t>(kFaultTrials));
    EXPECT_TRUE(std::is_sorted(line["x"].begin(), line["x"].end()));
  }
  EXPECT_EQ(data["figures"][1]["id"], "faults_failover");
}

TEST(ReportFolders, DefaultOutputIsInsideTheFolder) {
  const auto dir = scratch("default_out");
  write_synthetic_run(dir, SyntheticRun{});
  const auto file = rp::write_report(dir, std::nullopt);
  EXPECT_EQ(file, dir / "report.html");
  EXPECT_GT(fs::file_size(file), 1000u);
}

TEST(ReportFolders, NeitherRunNorStudyIsAnError) {
  const auto dir = scratch("empty");
  EXPECT_THROW(rp::detect_folder(dir), std::runtime_error);
  EXPECT_THROW(rp::detect_folder(dir / "missing"), std::runtime_error);
}

TEST(ReportFolders, MissingTicksColumnNamesFileAndColumn) {
  const auto dir = scratch("badcol");
  write_synthetic_run(dir, SyntheticRun{});
  std::ofstream(dir / "ticks.csv") << "tick,t,id,state,alive,rn,re\n0,0,10,LEAD,1,0,0\n";
  try {
    rp::load_run(dir);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ticks.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("'rd'"), std::string::npos) << what;
  }
}

TEST(ReportFolders, RaggedCsvRowNamesTheLine) {
  const auto dir = scratch("ragged");
  std::ofstream(dir / "x.csv") << "a,b\n1,2\n3\n";
  try {
    rp::read_csv(dir / "x.csv");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.csv:3"), std::string::npos) << e.what();
  }
}

TEST(ReportControllers, EveryThesisFigureHasPlotsWithData) {
  const auto data = rp::controllers_report_data();
  EXPECT_EQ(data["kind"], "controllers");
  std::set<std::string> groups;
  for (const auto& fig : data["figures"]) {
    groups.insert(fig["group"].get<std::string>().substr(0, 8));  // "Fig 3.5 ", "Fig 3.11"
    ASSERT_FALSE(fig["lines"].empty()) << fig["id"];
    std::size_t finite = 0;
    for (const auto& y : fig["lines"][0]["y"]) finite += y.is_number() ? 1 : 0;
    EXPECT_GT(finite, 10u) << fig["id"];
  }
  // Figs 3.5, 3.6, 3.8, 3.9, 3.11-3.17: the eleven response figures of the thesis.
  EXPECT_EQ(groups.size(), 11u);
  const std::string html = rp::render_html(data);
  EXPECT_EQ(embedded_data(html)["figures"].size(), data["figures"].size());
}

TEST(ReportStudy, RunsWithoutWidthArePlottedRunByRun) {
  const auto dir = scratch("building");
  std::ofstream(dir / "runs.csv")
      << "shape,seed,width,agents,success,failure_cause,min_pair_distance,min_wall_distance,max_rank\n"
         "building,1,0,100,1,,0.31,0.15,40\n"
         "building,2,0,100,0,disconnected,0.33,0.12,100\n";
  const auto data = rp::study_report_data(dir);
  ASSERT_EQ(data["figures"].size(), 2u);  // no Fig 5.13 (no width); distances and rank per run
  EXPECT_EQ(data["figures"][0]["lines"][0]["y"][1].get<double>(), 0.33);
  EXPECT_EQ(data["figures"][1]["lines"][0]["y"][1].get<double>(), 100.0);
  EXPECT_TRUE(data["runs_table"][0]["width"].is_null());
  EXPECT_EQ(data["runs_table"][0]["success_rate"].get<double>(), 50.0);
}

TEST(ReportDelay, CommandLagOfAShiftedFollowerIsFound) {
  constexpr int kLagTicks = 3;  // the follower repeats the leader's command 0.3 s later
  constexpr double kTs = 0.1;
  const auto dir = scratch("delay");
  nlohmann::json meta = {{"mode", "outdoor"}, {"Ts", kTs}, {"leader", 1}, {"agents", {1, 2}}};
  std::ofstream(dir / "meta.json") << meta.dump();
  std::ofstream t(dir / "ticks.csv");
  t << "tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank\n";
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<std::array<double, 2>> u_lead(400);
  for (auto& x : u_lead) x = {noise(rng), noise(rng)};
  for (int k = 0; k < 400; ++k) {
    const auto& ul = u_lead[k];
    const auto uf = k >= kLagTicks ? u_lead[k - kLagTicks] : std::array<double, 2>{0.0, 0.0};
    t << k << ',' << swarmnav::testing::num(k * kTs) << ",1,LEAD,1,0,0,-4,0,0,0," << ul[0] << ',' << ul[1]
      << ",0,,,,-1\n";
    t << k << ',' << swarmnav::testing::num(k * kTs) << ",2,FLOW,1,0,5,-4,0,0,0," << uf[0] << ',' << uf[1]
      << ",0,,,,-1\n";
  }
  t.close();
  const auto delays = rp::following_delays(rp::load_run(dir));
  ASSERT_EQ(delays.size(), 1u);
  EXPECT_EQ(delays[0].id, 2);
  EXPECT_NEAR(delays[0].lag, kLagTicks * kTs, 1e-9);
  EXPECT_GT(delays[0].correlation, 0.99);
}

TEST(ReportFolders, CutLastLineOfARunIsDropped) {
  const auto dir = scratch("cut");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = 10;
  write_synthetic_run(dir, s);
  std::ofstream(dir / "ticks.csv", std::ios::app) << "10,1.0,10,LEAD,1,0.5";  // stopped mid-row, no newline
  const auto run = rp::load_run(dir);
  EXPECT_EQ(run.ticks.size(), 10u);
  EXPECT_TRUE(rp::read_csv(dir / "ticks.csv").truncated);
}

TEST(ReportFolders, CutLastLineIsReportedAsAWarning) {
  const auto dir = scratch("cut_warned");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = 10;
  write_synthetic_run(dir, s);
  std::ofstream(dir / "ticks.csv", std::ios::app) << "10,1.0,10,LEAD,1,0.5";  // stopped mid-row, no newline
  std::vector<std::string> warnings;
  rp::report_html(dir, {}, &warnings);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings.front().find("ticks.csv"), std::string::npos) << warnings.front();
  EXPECT_NE(rp::run_report_data(rp::load_run(dir))["warnings"].dump().find("ticks.csv"), std::string::npos);
}

TEST(ReportFolders, CompleteRunHasNoCutRowWarning) {
  const auto dir = scratch("whole");
  SyntheticRun s;
  s.agents = kAgents, s.ticks = 10;
  write_synthetic_run(dir, s);
  for (const auto& w : rp::load_run(dir).warnings) EXPECT_EQ(w.find("was cut"), std::string::npos) << w;
}

TEST(ReportGeometry, WallIndexEqualsBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-20.0, 20.0), len(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::array<double, 4>> walls;
    const int n_walls = 1 + trial * 10;
    for (int k = 0; k < n_walls; ++k) {
      const double n = u(rng), e = u(rng);
      walls.push_back({n, e, n + len(rng), e + (k % 3 == 0 ? 0.0 : len(rng))});
    }
    const rp::WallIndex index(walls);
    for (int i = 0; i < 200; ++i) {
      const double n = 1.5 * u(rng), e = 1.5 * u(rng);  // inside and outside the walls' box
      double brute = INFINITY;
      for (const auto& w : walls) brute = std::min(brute, rp::point_segment_distance(n, e, w[0], w[1], w[2], w[3]));
      EXPECT_DOUBLE_EQ(index.distance(n, e), brute) << "trial " << trial << " point " << n << "," << e;
    }
  }
  EXPECT_TRUE(std::isinf(rp::WallIndex({}).distance(0, 0)));
}
