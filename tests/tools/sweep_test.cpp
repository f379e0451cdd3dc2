// `swarmnav sweep` (tools/sweep.hpp): a small delay/loss grid on the default mission writes a
// sweep.csv the report reads, results do not depend on the thread count, the ideal cell succeeds,
// a pathological loss is recorded as whatever it gives, the seed only changes the channel draws,
// and bad option lists fail naming the option and value.
#include "swarmnav/tools/sweep.hpp"
#include "swarmnav/scenario/scenario.hpp"
#include "swarmnav/tools/report.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "../support/cli.hpp"

namespace fs = std::filesystem;
using swarmnav::tools::SweepOptions;
using swarmnav::tools::SweepRow;

namespace {

constexpr int kAgents = 8;          // the default mission (4.5.2)
constexpr double kTauLow = 0.0;     // s
constexpr double kTauThesis = 0.2;  // s, measured in 4.5.3
constexpr double kLossNone = 0.0;
constexpr double kLossSome = 0.2;
constexpr double kLossPathological = 0.95;  // 19 of 20 messages lost
constexpr int kOneRun = 1;

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("swarmnav_sweep_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  if (!s.empty() && s.back() == ',') out.push_back("");
  return out;
}

using Shell = swarmnav::testing::CliResult;
Shell sh(const std::string& args) { return swarmnav::testing::run_swarmnav(args); }

SweepOptions small_grid(int threads) {
  SweepOptions o;
  o.tau = {kTauLow, kTauThesis};
  o.loss = {kLossNone, kLossSome};
  o.runs = kOneRun;
  o.threads = threads;
  return o;
}

std::vector<std::string> csv_lines(const std::vector<SweepRow>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(swarmnav::tools::sweep_csv_line(r));
  return out;
}

const swarmnav::scenario::Scenario& base() {
  static const auto s = swarmnav::scenario::default_outdoor_scenario(kAgents);
  return s;
}

}  // namespace

TEST(Sweep, SmallGridWritesOneCsvRowPerRunWithTheReportColumns) {
  const SweepOptions o = small_grid(2);
  const auto rows = swarmnav::tools::run_sweep(base(), o);
  const fs::path dir = temp_dir("csv");
  swarmnav::tools::write_sweep_csv(dir / "sweep.csv", rows);
  const auto lines = lines_of(dir / "sweep.csv");
  ASSERT_EQ(lines.size(), 1u + o.tau.size() * o.loss.size() * o.runs);
  const auto header = split(lines[0]);
  ASSERT_GE(header.size(), 4u);
  EXPECT_EQ(header[0], "tau_com");
  EXPECT_EQ(header[1], "loss");
  EXPECT_EQ(header[2], "seed");
  EXPECT_EQ(header[3], "success");
  EXPECT_EQ(header, swarmnav::tools::sweep_csv_header());
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split(lines[i]).size(), header.size()) << lines[i];
}

TEST(Sweep, ReportReadsTheSweepFolder) {
  const fs::path dir = temp_dir("report");
  const Shell r = sh("sweep --tau 0,0.2 --loss 0,0.2 --runs 1 --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "sweep.json"));
  const Shell rep = sh("report " + dir.string() + " --out " + (dir / "report.html").string());
  EXPECT_EQ(rep.exit_code, 0) << rep.output;
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  const auto data = swarmnav::tools::report::study_report_data(dir);
  EXPECT_EQ(data["sweep_count"].get<std::size_t>(), 4u);
  bool heatmap = false;
  for (const auto& f : data["figures"]) heatmap = heatmap || f["id"] == "sweep_success";
  EXPECT_TRUE(heatmap);
}

TEST(Sweep, ResultsAreIdenticalWithOneAndTwoThreads) {
  const auto one = swarmnav::tools::run_sweep(base(), small_grid(1));
  const auto two = swarmnav::tools::run_sweep(base(), small_grid(2));
  EXPECT_EQ(csv_lines(one), csv_lines(two));
}

TEST(Sweep, NoDelayNoLossCellSucceeds) {
  SweepOptions o = small_grid(1);
  o.tau = {kTauLow};
  o.loss = {kLossNone};
  const auto rows = swarmnav::tools::run_sweep(base(), o);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].success) << rows[0].failure_cause << " " << rows[0].error;
  EXPECT_TRUE(rows[0].failure_cause.empty());
}

TEST(Sweep, PathologicalLossIsRecordedHonestlyAndDeterministically) {
  SweepOptions o = small_grid(2);
  o.tau = {kTauThesis};
  o.loss = {kLossPathological};
  o.runs = 2;
  const auto a = swarmnav::tools::run_sweep(base(), o);
  const auto b = swarmnav::tools::run_sweep(base(), o);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(csv_lines(a), csv_lines(b));
  for (const auto& r : a) {
    EXPECT_EQ(r.loss, kLossPathological);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.success, r.failure_cause.empty()) << r.failure_cause;  // a failure always has a cause
    EXPECT_EQ(split(swarmnav::tools::sweep_csv_line(r)).size(), swarmnav::tools::sweep_csv_header().size());
  }
}

TEST(Sweep, SeedChangesNothingWithoutLossOrJitter) {
  SweepOptions o = small_grid(1);
  o.tau = {kTauThesis};
  o.loss = {kLossNone};
  o.runs = 2;
  const auto rows = swarmnav::tools::run_sweep(base(), o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NE(rows[0].seed, rows[1].seed);
  auto s0 = rows[0].summary, s1 = rows[1].summary;
  EXPECT_EQ(s0, s1);
}

TEST(Sweep, SeedChangesTheLossDraws) {
  SweepOptions o = small_grid(1);
  o.tau = {kTauThesis};
  o.loss = {kLossSome};
  o.runs = 2;
  const auto rows = swarmnav::tools::run_sweep(base(), o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NE(rows[0].summary["flow"], rows[1].summary["flow"]);
}

TEST(Sweep, BadListsNameTheOptionAndValue) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using swarmnav::tools::parse_number_list;
  EXPECT_NE(message([] { parse_number_list("", "--tau"); }).find("--tau"), std::string::npos);
  EXPECT_NE(message([] { parse_number_list("0,abc", "--tau"); }).find("'abc'"), std::string::npos);
  EXPECT_NE(message([] { parse_number_list("0,nan", "--loss"); }).find("nan"), std::string::npos);
  EXPECT_NE(message([] { parse_number_list("0,,1", "--loss"); }).find("--loss"), std::string::npos);
  EXPECT_NE(message([] { parse_number_list("0.1x", "--loss"); }).find("0.1x"), std::string::npos);
  SweepOptions o;
  o.tau = {-0.1};
  const std::string neg = message([&] { swarmnav::tools::validated(o, base()); });
  EXPECT_NE(neg.find("--tau = -0.1"), std::string::npos) << neg;
  o = SweepOptions{};
  o.loss = {0.0, 1.0};
  const std::string one = message([&] { swarmnav::tools::validated(o, base()); });
  EXPECT_NE(one.find("--loss = 1"), std::string::npos) << one;
  o = SweepOptions{};
  o.loss = {0.8};
  o.burst = 2.0;  // the Gilbert chain needs >= 0.8 / 0.2 = 4
  const std::string burst = message([&] { swarmnav::tools::validated(o, base()); });
  EXPECT_NE(burst.find("--burst = 2"), std::string::npos) << burst;
}

TEST(Sweep, CommandRejectsBadListWithExitCodeOne) {
  const Shell r = sh("sweep --loss 0,1 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--loss = 1"), std::string::npos) << r.output;
  const Shell t = sh("sweep --tau '' --quiet");
  EXPECT_EQ(t.exit_code, 1) << t.output;
  EXPECT_NE(t.output.find("--tau"), std::string::npos) << t.output;
}
