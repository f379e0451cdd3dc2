#include "swarmnav/process/run_text.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace swarmnav::process {

std::string missing_ids(const std::vector<core::AgentId>& ids, const std::set<core::AgentId>& ready,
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

void add_json_key(const std::string& file, const std::string& key, const nlohmann::json& value) {
  nlohmann::json j;
  {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("add_json_key: cannot read " + file);
    j = nlohmann::json::parse(in);
  }
  j[key] = value;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("add_json_key: cannot write " + file);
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

}  // namespace swarmnav::process
