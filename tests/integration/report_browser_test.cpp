// `swarmnav report` in a real browser: headless Chromium opens the report of real runs (the
// in-process outdoor mission, an indoor corridor run, a corridor study) and of the controller
// figures with the fragment #selftest. The page plays, moves its slider, inspects what it drew
// (agent screen positions and canvas pixels, plot ink, PNG/SVG export) and writes a JSON verdict
// into the DOM, which --dump-dom returns. Screenshots are kept in
// <build>/test-output/report_browser/.
#include "../tools/report_fixture.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kChromium = "/usr/bin/chromium";
const fs::path kSwarmnav = fs::path(SWARMNAV_BIN_DIR) / "swarmnav";
constexpr int kTimeoutS = 180;
constexpr int kVirtualTimeMs = 10000;  // the self test needs about 2 s of page time

fs::path out_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::path(SWARMNAV_BIN_DIR).parent_path() / "test-output" / "report_browser";
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Runs argv in its own process group with stdout (and stderr) to files; kills the whole group on
// timeout and always reaps. Returns the exit status, or -1 on timeout / abnormal end.
int run(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err, int timeout_s = kTimeoutS) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    setpgid(0, 0);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o >= 0) dup2(o, 1);
    if (e >= 0) dup2(e, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so the group exists before any kill below
  // Wait without reaping (WNOWAIT): while the leader is a zombie its group id cannot be reused, so
  // killing the group afterwards only reaches processes this test started.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  bool timed_out = false;
  for (;;) {
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(-pid, SIGKILL);  // the whole group: on timeout, and helpers the browser may leave behind
  int status = 0;
  waitpid(pid, &status, 0);
  if (timed_out) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> chromium_args(const fs::path& profile) {
  return {kChromium.string(),
          "--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--disable-quic",
          "--no-first-run",
          "--disable-background-networking",
          "--disable-component-update",
          "--disable-sync",
          "--user-data-dir=" + profile.string(),
          "--window-size=1400,1000"};
}

std::string unescape_html(std::string s) {
  const std::pair<const char*, const char*> ents[] = {
      {"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : ents)
    for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += std::string(to).size())
      s.replace(p, std::string(from).size(), to);
  return s;
}

// Opens `html` with #selftest in headless Chromium and returns the page's verdict; also writes a
// screenshot <name>.png of the page as opened without the fragment.
nlohmann::json browser_verdict(const fs::path& html, const std::string& name) {
  const fs::path dir = out_dir();
  const fs::path profile = dir / ("profile-" + name);
  fs::remove_all(profile);
  auto args = chromium_args(profile);
  args.push_back("--virtual-time-budget=" + std::to_string(kVirtualTimeMs));
  args.push_back("--dump-dom");
  args.push_back("file://" + fs::absolute(html).string() + "#selftest");
  const fs::path dom = dir / (name + ".dom.html"), err = dir / (name + ".chromium.log");
  const int rc = run(args, dom, err);
  EXPECT_EQ(rc, 0) << "chromium --dump-dom failed; see " << err;
  const std::string page = slurp(dom);
  const std::string open = "<pre id=\"selftest-verdict\">";
  const auto a = page.find(open);
  const auto b = a == std::string::npos ? a : page.find("</pre>", a);
  nlohmann::json verdict;
  if (a != std::string::npos && b != std::string::npos) {
    const std::string text = unescape_html(page.substr(a + open.size(), b - a - open.size()));
    verdict = nlohmann::json::parse(text, nullptr, false);
  }
  std::ofstream(dir / (name + ".verdict.json")) << verdict.dump(2);

  fs::remove_all(profile);
  auto shot = chromium_args(profile);
  shot.push_back("--virtual-time-budget=2000");
  shot.push_back("--screenshot=" + (dir / (name + ".png")).string());
  shot.push_back("file://" + fs::absolute(html).string());
  EXPECT_EQ(run(shot, dir / (name + ".shot.out"), dir / (name + ".shot.log")), 0);
  EXPECT_TRUE(fs::exists(dir / (name + ".png")) && fs::file_size(dir / (name + ".png")) > 10000)
      << "screenshot " << name;
  fs::remove_all(profile);
  return verdict;
}

void expect_run_verdict(const nlohmann::json& v, const std::string& what) {
  ASSERT_TRUE(v.is_object()) << what << ": no verdict in the DOM (page error or self test did not finish)";
  ASSERT_FALSE(v.contains("error")) << what << ": " << v["error"];
  const auto& c = v["checks"];
  EXPECT_TRUE(c["initial"]["ok"].get<bool>()) << what << " initial frame: " << c["initial"].dump();
  EXPECT_TRUE(c["play"]["ok"].get<bool>()) << what << " play: " << c["play"].dump();
  EXPECT_TRUE(c["slider"]["ok"].get<bool>()) << what << " slider: " << c["slider"].dump();
  EXPECT_TRUE(c["plots"]["ok"].get<bool>()) << what << " plots: " << v["plots"].dump();
  EXPECT_TRUE(c["topview_png"]["ok"].get<bool>()) << what;
  for (const auto& p : v["plots"]) {
    EXPECT_GT(p["points"].get<int>(), 0) << what << " plot without data: " << p["title"];
    EXPECT_TRUE(p["svg_ok"].get<bool>() && p["png_ok"].get<bool>()) << what << " export of " << p["title"];
  }
  EXPECT_TRUE(v["ok"].get<bool>()) << what;
}

class ReportBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kChromium))
      GTEST_SKIP() << kChromium << " is absent: install the Debian package chromium to run the browser tests";
  }
  // swarmnav <args>; fails the test on a non-zero exit.
  void swarmnav(std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), kSwarmnav.string());
    const fs::path log = out_dir() / (name + ".log");
    ASSERT_EQ(run(args, log, out_dir() / (name + ".err")), 0)
        << "swarmnav failed: " << slurp(out_dir() / (name + ".err"));
  }
};

TEST_F(ReportBrowser, OutdoorRunPlaysMovesAgentsAndPlots) {
  const fs::path run_dir = out_dir() / "outdoor_run";
  fs::remove_all(run_dir);
  swarmnav({"run", "--inproc", "--out", run_dir.string()}, "outdoor_run");  // the default 8-agent mission
  swarmnav({"report", run_dir.string(), "--out", (out_dir() / "outdoor.html").string()}, "outdoor_report");
  const auto v = browser_verdict(out_dir() / "outdoor.html", "outdoor");
  expect_run_verdict(v, "outdoor");
  // Figs 4.17-4.19 (three axes each), 4.21, 4.22, 4.23, 4.24 and the live count.
  EXPECT_EQ(v["plots"].size(), 14u);
}

TEST_F(ReportBrowser, IndoorRunAndStudyReports) {
  // A small real corridor study that records its runs: one indoor run folder and a study folder.
  const fs::path study = out_dir() / "corridor_study";
  fs::remove_all(study);
  swarmnav({"study", "corridor", "--shape", "straight,L", "--widths", "0.7,0.9", "--runs", "1", "--agents", "10",
            "--threads", "1", "--quiet", "--record", "--out", study.string()},
           "corridor_study");
  fs::path indoor_run;
  for (const auto& e : fs::directory_iterator(study / "runs"))
    if (e.path().filename().string().rfind("L_", 0) == 0) indoor_run = e.path();
  ASSERT_FALSE(indoor_run.empty()) << "no recorded L-corridor run under " << study / "runs";
  swarmnav({"report", indoor_run.string(), "--out", (out_dir() / "indoor.html").string()}, "indoor_report");
  const auto v = browser_verdict(out_dir() / "indoor.html", "indoor");
  expect_run_verdict(v, "indoor");
  // Position, velocity and input (north, east), Figs 5.14-5.17 and the live count.
  EXPECT_EQ(v["plots"].size(), 11u);

  // The study report, with delay/loss heat maps from a sweep.csv (format of docs/REPORT.md).
  swarmnav::testing::write_synthetic_sweep(study, 2);
  swarmnav({"report", study.string(), "--out", (out_dir() / "study.html").string()}, "study_report");
  const auto s = browser_verdict(out_dir() / "study.html", "study");
  ASSERT_TRUE(s.is_object()) << "study: no verdict";
  EXPECT_TRUE(s["ok"].get<bool>()) << s.dump();
  EXPECT_EQ(s["plots"].size(), 4u);  // Fig 5.13 and three heat maps (success, min_pair_distance, time)
}

TEST_F(ReportBrowser, RealSweepHeatMaps) {
  // A real delay/loss sweep of the default outdoor mission (swarmnav sweep), then its report.
  const fs::path sweep = out_dir() / "sweep";
  fs::remove_all(sweep);
  swarmnav({"sweep", "--tau", "0.1,0.3", "--loss", "0,0.2", "--runs", "1", "--quiet", "--out", sweep.string()},
           "sweep");
  swarmnav({"report", sweep.string(), "--out", (out_dir() / "sweep.html").string()}, "sweep_report");
  const auto v = browser_verdict(out_dir() / "sweep.html", "sweep");
  ASSERT_TRUE(v.is_object()) << "sweep: no verdict";
  EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
  ASSERT_GE(v["plots"].size(), 1u);  // at least the success-rate heat map
  for (const auto& p : v["plots"]) {
    EXPECT_GT(p["points"].get<int>(), 0) << "sweep plot without data: " << p["title"];
    // Inputs held constant over the sweep are not plotted as metrics.
    const std::string title = p["title"].get<std::string>();
    EXPECT_EQ(title.find("burst_length"), std::string::npos) << title;
    EXPECT_EQ(title.find("jitter"), std::string::npos) << title;
  }
}

TEST_F(ReportBrowser, RealFaultCampaignReport) {
  // A real leader-kill campaign of the default outdoor mission (swarmnav sweep --fault), then its
  // report: the campaign table and the closest-pair and failover plots.
  const fs::path faults = out_dir() / "faults";
  fs::remove_all(faults);
  swarmnav({"sweep", "--fault", "leader", "--trials", "3", "--at", "40,90", "--quiet", "--out", faults.string()},
           "faults");
  swarmnav({"report", faults.string(), "--out", (out_dir() / "faults.html").string()}, "faults_report");
  const auto v = browser_verdict(out_dir() / "faults.html", "faults");
  ASSERT_TRUE(v.is_object()) << "faults: no verdict";
  EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
  ASSERT_EQ(v["plots"].size(), 2u);  // closest pair and failover time against the fault time
  for (const auto& p : v["plots"]) EXPECT_EQ(p["points"].get<int>(), 3) << "fault plot: " << p["title"];
}

TEST_F(ReportBrowser, BuildingStudyReport) {
  const fs::path study = out_dir() / "building_study";
  fs::remove_all(study);
  swarmnav({"study", "building", "--runs", "2", "--agents", "10", "--threads", "1", "--quiet", "--out", study.string()},
           "building_study");
  swarmnav({"report", study.string(), "--out", (out_dir() / "building.html").string()}, "building_report");
  const auto v = browser_verdict(out_dir() / "building.html", "building");
  ASSERT_TRUE(v.is_object()) << "building: no verdict";
  EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
  EXPECT_EQ(v["plots"].size(), 2u);  // per run: closest pair / wall, maximum rank
}

TEST_F(ReportBrowser, ControllerFiguresPlot) {
  swarmnav({"report", "--controllers", "--out", (out_dir() / "controllers.html").string()}, "controllers_report");
  const auto v = browser_verdict(out_dir() / "controllers.html", "controllers");
  ASSERT_TRUE(v.is_object()) << "controllers: no verdict";
  EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
  for (const auto& p : v["plots"]) EXPECT_GT(p["points"].get<int>(), 0) << p["title"];
}

}  // namespace
