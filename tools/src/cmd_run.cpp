// `swarmnav run [SCENARIO] --inproc [--out DIR] [--json]`: runs a mission and writes its run folder
// (docs/RUN-FOLDER.md).
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/run_options.hpp"
#include "swarmnav/tools/indoor_run.hpp"
#include "swarmnav/tools/launcher.hpp"

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace swarmnav::tools {

std::string missing_ids(const std::vector<transport::AgentId>& ids, const std::set<transport::AgentId>& ready,
                        std::size_t limit) {
  std::string out;
  std::size_t listed = 0;
  for (const auto id : ids) {
    if (ready.count(id)) continue;
    if (listed++ == limit) break;
    out += (out.empty() ? "" : ",") + std::to_string(id);
  }
  return out;
}

sim::MissionConfig mission_config(const scenario::Scenario& s) {
  if (s.mode != scenario::Mode::Outdoor) throw std::invalid_argument("mission_config: scenario '" + s.name + "' is not outdoor");
  sim::MissionConfig m;
  m.name = s.name;
  m.scenario_yaml = scenario::to_yaml(s);
  m.clock = scenario::to_string(s.clock);
  m.seed = s.seed;
  m.duration = s.duration;
  m.swarm_id = s.swarm_id;
  for (const auto& a : s.agents) {
    m.ids.push_back(a.id);
    m.homes_o.push_back(a.home_o);
  }
  m.leader = s.leader;
  m.waypoints_o = s.waypoints;
  m.outdoor = s.outdoor;
  m.channel = s.channel;
  for (const auto& f : s.faults) m.faults.push_back({f.t, f.agent, f.kind});
  m.on_failure = s.on_failure == scenario::FailurePolicy::Land ? sim::DeadBehaviour::Land : sim::DeadBehaviour::Hover;
  return m;
}

sim::RunResult run_outdoor_inproc(const scenario::Scenario& s, const RunOptions& opts) {
  std::function<void(const sim::Progress&)> progress;
  if (opts.progress) {
    progress = [](const sim::Progress& p) {
      std::fprintf(stderr, "\r  t = %7.1f s  phase %-4s  agents alive %zu/%zu ", p.t, sim::to_string(p.phase), p.alive,
                   p.agents);
      std::fflush(stderr);
    };
  }
  sim::RunResult r = sim::run_inproc(mission_config(s), opts.out_dir, progress);
  if (opts.progress) std::fprintf(stderr, "\n");
  return r;
}

namespace {
std::string fmt_time(const nlohmann::json& v) {
  if (v.is_null()) return "never";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << v.get<double>() << " s";
  return os.str();
}
std::string fmt_num(const nlohmann::json& v, int prec = 2) {
  if (v.is_null()) return "-";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v.get<double>();
  return os.str();
}
const char* yes(const nlohmann::json& b) { return b.get<bool>() ? "yes" : "NO"; }
}  // namespace

std::string format_timeline(const nlohmann::json& s) {
  std::ostringstream os;
  const auto& t = s["times"];
  os << "timeline (sim time)\n";
  os << "  formation started      " << fmt_time(t["form_start"]) << "\n";
  os << "  formation reached      " << fmt_time(t["formation_reached"]) << "\n";
  int i = 1;
  for (const auto& w : t["waypoints"]) os << "  waypoint " << i++ << "             " << fmt_time(w) << "\n";
  os << "  followers home         " << fmt_time(t["followers_home"]) << "\n";
  os << "  leader finished        " << fmt_time(t["leader_finished"]) << "\n";
  os << "  all home               " << fmt_time(t["all_home"]) << "\n";
  os << "results\n";
  os << "  formation reached " << yes(s["formation_reached"]) << ", all waypoints " << yes(s["all_waypoints"])
     << ", all home " << yes(s["all_home"]) << ", no collision " << yes(s["no_collision"])
     << (s["timed_out"].get<bool>() ? ", TIMED OUT" : "") << "\n";
  const auto& md = s["min_distance"];
  os << "  min distance (m)  init " << fmt_num(md["init"]) << "  form " << fmt_num(md["form"]) << "  flow "
     << fmt_num(md["flow"]) << "  stop " << fmt_num(md["stop"]) << "  (d_q = " << fmt_num(s["d_q"]) << ")\n";
  const auto& nd = s["flow"]["neighbour_distance"];
  const auto& te = s["flow"]["tracking_error"];
  os << "  FLOW neighbour distance (m)  mean " << fmt_num(nd["mean"]) << "  min " << fmt_num(nd["min"]) << "  max "
     << fmt_num(nd["max"]) << "\n";
  os << "  FLOW tracking error (m)      mean " << fmt_num(te["mean"]) << "  max " << fmt_num(te["max"]) << "\n";
  os << "  wall time " << fmt_num(s["wall_time"], 3) << " s, real-time factor " << fmt_num(s["real_time_factor"], 0)
     << "x\n";
  os << "  success " << yes(s["success"]) << "\n";
  return os.str();
}

namespace {

std::string default_out_dir(const scenario::Scenario& s) {
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::gmtime(&now));
  return "runs/" + (s.name.empty() ? std::string("run") : s.name) + "-" + buf;
}

void run_command(const RunOptions& o_in) {
  RunOptions o = o_in;
  const scenario::Scenario s =
      o.scenario_path.empty() ? scenario::default_outdoor_scenario(8) : scenario::load_scenario_file(o.scenario_path);
  if (o.out_dir.empty()) o.out_dir = default_out_dir(s);
  if (!o.inproc) {
    // One process per agent + the sim + a discovery server on 127.0.0.1 (tools/launcher.hpp).
    exit_code() = run_dds(s, o.out_dir, o.json);
    return;
  }
  if (s.mode == scenario::Mode::Indoor) {
    exit_code() = run_indoor_inproc(s, o.out_dir, o.json);
    return;
  }
  o.progress = !o.json && ::isatty(STDERR_FILENO);
  const sim::RunResult r = run_outdoor_inproc(s, o);
  if (o.json) {
    std::cout << r.summary.dump(2) << "\n";
  } else {
    std::cout << "scenario " << s.name << " (" << s.agents_count() << " agents, leader " << s.leader << ")\n"
              << format_timeline(r.summary) << "run folder: " << o.out_dir << "\n";
  }
  if (!r.summary["success"].get<bool>()) exit_code() = 2;
}

CommandRegistrar reg{"run", "Run a mission (agent processes over Fast DDS, or in one process with --inproc) and write its run folder", [](CLI::App& app) {
                       auto o = std::make_shared<RunOptions>();
                       app.add_option("scenario", o->scenario_path, "Scenario file (YAML); none: the built-in default "
                                                                    "outdoor mission (8 agents)");
                       app.add_flag("--inproc", o->inproc, "Run every agent and the sim in this process (MemoryBus) instead of one process per agent over DDS");
                       app.add_option("--out", o->out_dir, "Run folder (default runs/<name>-<UTC time>)");
                       app.add_flag("--json", o->json, "Print summary.json instead of the timeline");
                       app.callback([o] { run_command(*o); });
                     }};

}  // namespace
}  // namespace swarmnav::tools
