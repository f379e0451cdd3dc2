// Reading the run folder (docs/RUN-FOLDER.md) and computing the swarm metrics plotted by the report.
#include "swarmnav/tools/report.hpp"

#include "swarmnav/agent/formation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace swarmnav::tools::report {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::runtime_error file_error(const fs::path& file, std::size_t line, const std::string& what) {
  return std::runtime_error(file.string() + (line ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

// Splits one CSV record; `in_quotes` carries over a quoted field that spans lines.
void split_record(const std::string& line, std::vector<std::string>& fields, std::string& cur, bool& in_quotes) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.push_back(std::move(cur));
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
}

double parse_double(const std::string& s, const fs::path& file, std::size_t line, const char* column) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0')
    throw file_error(file, line, std::string("column ") + column + ": not a number: '" + s + "'");
  return x;
}

std::int64_t parse_int(const std::string& s, const fs::path& file, std::size_t line, const char* column) {
  const double x = parse_double(s, file, line, column);
  // 2^63 bounds the cast to int64 (a larger value is no tick, id or flag of a run).
  if (!std::isfinite(x) || x != std::floor(x) || std::abs(x) >= 9223372036854775808.0)
    throw file_error(file, line, std::string("column ") + column + ": not an integer: '" + s + "'");
  return static_cast<std::int64_t>(x);
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw file_error(file, 0, "cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw file_error(file, 0, std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace

double meta_param(const nlohmann::json& meta, const char* key, double fallback) {
  if (meta.contains(key) && meta[key].is_number()) return meta[key].get<double>();
  if (meta.contains("params") && meta["params"].is_object() && meta["params"].contains(key) &&
      meta["params"][key].is_number())
    return meta["params"][key].get<double>();
  return fallback;
}

namespace {

double dist3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

bool finite3(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

constexpr double kCellLimit = 1073741824.0;  // 2^30 grid cells each way, see for_each_close_pair

// One hash key for a pair of integer coordinates (grid cells, hexagonal slots): the low 32 bits of
// each, mixed unsigned (a shift of a negative signed value is undefined).
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) ^ (static_cast<std::uint64_t>(b) & 0xffffffffULL);
}

// Pairs of live agents closer than `radius` (3-D distance), found through a horizontal grid of cell
// `radius`: a pair within `radius` in 3-D is within `radius` horizontally, hence in adjacent cells.
template <class F>
void for_each_close_pair(const std::vector<const TickRow*>& rows, double radius, F&& f) {
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  // Cells clamped to +-2^30 so the cast and the key stay defined for any finite position (a far
  // outlier shares an edge cell; distances are still exact).
  auto cell = [radius](double x) {
    return static_cast<std::int64_t>(std::clamp(std::floor(x / radius), -kCellLimit, kCellLimit));
  };
  for (std::size_t i = 0; i < rows.size(); ++i)
    grid[pair_key(cell(rows[i]->r_o[0]), cell(rows[i]->r_o[1]))].push_back(i);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto cx = cell(rows[i]->r_o[0]), cy = cell(rows[i]->r_o[1]);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(pair_key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (std::size_t j : it->second) {
          if (j <= i) continue;
          const double d = dist3(rows[i]->r_o, rows[j]->r_o);
          if (d < radius) f(i, j, d);
        }
      }
  }
}

// m, minimum distance over all pairs: the grid search finds it when some pair is closer than
// `radius`; otherwise all pairs are compared (small swarms) or NaN is returned (the minimum is then
// known only to exceed `radius`).
double min_pair_distance(const std::vector<const TickRow*>& rows, double radius) {
  double best = std::numeric_limits<double>::infinity();
  for_each_close_pair(rows, radius, [&](std::size_t, std::size_t, double d) { best = std::min(best, d); });
  if (std::isfinite(best)) return best;
  if (rows.size() < 2 || rows.size() > 2000) return kNaN;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = i + 1; j < rows.size(); ++j) best = std::min(best, dist3(rows[i]->r_o, rows[j]->r_o));
  return best;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable read_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw file_error(file, 0, "cannot open");
  return parse_csv(in, file);
}

CsvTable parse_csv(std::istream& in, const fs::path& file) {
  CsvTable table;
  table.file = file;
  std::string line, cur;
  std::vector<std::string> fields;
  bool in_quotes = false;
  std::size_t lineno = 0, start = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const bool unterminated = in.eof();  // the file ends without a newline on this line
    if (!in_quotes) {
      start = lineno;
      if (line.empty() || line == "\r") continue;
    } else {
      cur += '\n';
    }
    split_record(line, fields, cur, in_quotes);
    if (in_quotes) continue;
    fields.push_back(std::move(cur));
    cur.clear();
    if (table.header.empty()) {
      table.header = std::move(fields);
    } else {
      if (fields.size() != table.header.size()) {
        // A run that stopped mid-write can leave a cut last line: drop it, keep the rest.
        if (unterminated) {
          table.truncated = true;
          break;
        }
        throw file_error(
            file, start,
            "expected " + std::to_string(table.header.size()) + " fields, got " + std::to_string(fields.size()));
      }
      table.rows.push_back(std::move(fields));
      table.lines.push_back(start);
    }
    fields.clear();
  }
  if (in_quotes) {
    if (table.header.empty()) throw file_error(file, start, "unterminated quoted field");
    table.truncated = true;  // cut inside a quoted field of the last line
  }
  if (table.header.empty()) throw file_error(file, 0, "empty file (no header)");
  return table;
}

double point_segment_distance(double n, double e, double n1, double e1, double n2, double e2) {
  const double dn = n2 - n1, de = e2 - e1;
  const double len2 = dn * dn + de * de;
  double s = 0.0;
  if (len2 > 0.0) s = std::clamp(((n - n1) * dn + (e - e1) * de) / len2, 0.0, 1.0);
  const double pn = n1 + s * dn - n, pe = e1 + s * de - e;
  return std::sqrt(pn * pn + pe * pe);
}

WallIndex::WallIndex(std::vector<std::array<double, 4>> walls) : walls_(std::move(walls)) {
  if (walls_.empty()) return;
  double n1 = INFINITY, e1 = INFINITY, n2 = -INFINITY, e2 = -INFINITY;
  for (const auto& w : walls_) {
    n1 = std::min({n1, w[0], w[2]}), n2 = std::max({n2, w[0], w[2]});
    e1 = std::min({e1, w[1], w[3]}), e2 = std::max({e2, w[1], w[3]});
  }
  // About 64 cells along the longer side, none smaller than 0.1 m.
  cell_ = std::max(0.1, std::max(n2 - n1, e2 - e1) / 64.0);
  n0_ = n1, e0_ = e1;
  rows_ = static_cast<long>(std::floor((n2 - n1) / cell_)) + 1;
  cols_ = static_cast<long>(std::floor((e2 - e1) / cell_)) + 1;
  cells_.assign(static_cast<std::size_t>(rows_ * cols_), {});
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const auto& w = walls_[k];
    const long r1 = static_cast<long>((std::min(w[0], w[2]) - n0_) / cell_),
               r2 = static_cast<long>((std::max(w[0], w[2]) - n0_) / cell_);
    const long c1 = static_cast<long>((std::min(w[1], w[3]) - e0_) / cell_),
               c2 = static_cast<long>((std::max(w[1], w[3]) - e0_) / cell_);
    for (long r = r1; r <= std::min(r2, rows_ - 1); ++r)
      for (long c = c1; c <= std::min(c2, cols_ - 1); ++c) cells_[static_cast<std::size_t>(r * cols_ + c)].push_back(k);
  }
}

double WallIndex::distance(double n, double e) const {
  double best = std::numeric_limits<double>::infinity();
  if (walls_.empty() || !std::isfinite(n) || !std::isfinite(e)) return best;
  auto test = [&](std::size_t k) {
    const auto& w = walls_[k];
    best = std::min(best, point_segment_distance(n, e, w[0], w[1], w[2], w[3]));
  };
  const long r0 = static_cast<long>(std::floor((n - n0_) / cell_)),
             c0 = static_cast<long>(std::floor((e - e0_) / cell_));
  if (r0 < 0 || c0 < 0 || r0 >= rows_ || c0 >= cols_) {  // outside the walls' box: compare all
    for (std::size_t k = 0; k < walls_.size(); ++k) test(k);
    return best;
  }
  // Ring R (Chebyshev distance R in cells) holds walls at least (R - 1) cells away, so after ring R
  // every unvisited wall is at least R cells away.
  const long max_ring = std::max({r0, c0, rows_ - 1 - r0, cols_ - 1 - c0});
  for (long R = 0; R <= max_ring; ++R) {
    for (long r = r0 - R; r <= r0 + R; ++r) {
      if (r < 0 || r >= rows_) continue;
      const bool edge_row = r == r0 - R || r == r0 + R;
      for (long c = c0 - R; c <= c0 + R; c += (edge_row || R == 0) ? 1 : 2 * R) {
        if (c < 0 || c >= cols_) continue;
        for (std::size_t k : cells_[static_cast<std::size_t>(r * cols_ + c)]) test(k);
      }
    }
    if (best <= static_cast<double>(R) * cell_) break;
  }
  return best;
}

RunData load_run(const fs::path& run_dir) {
  RunData run;
  run.meta = read_json(run_dir / "meta.json");
  if (fs::exists(run_dir / "summary.json")) run.summary = read_json(run_dir / "summary.json");

  const CsvTable ticks = read_csv(run_dir / "ticks.csv");
  if (ticks.truncated)
    run.warnings.push_back("ticks.csv: the last row was cut (the run stopped while writing it) and is not shown");
  if (run.summary.is_null())
    run.warnings.push_back("no summary.json: the run did not finish (a crash, a kill or a stop before its end)");
  const char* names[] = {"tick", "t",  "id", "state", "alive", "rn", "re", "rd", "vn",
                         "ve",   "vd", "un", "ue",    "ud",    "tn", "te", "td", "rank"};
  int col[18];
  for (int c = 0; c < 18; ++c) {
    col[c] = ticks.column(names[c]);
    if (col[c] < 0 && std::string(names[c]) != "rank")
      throw file_error(ticks.file, 1, std::string("missing column '") + names[c] + "'");
  }
  if (run.meta.contains("agents") && run.meta["agents"].is_array())
    for (const auto& id : run.meta["agents"]) run.ids.push_back(id.get<std::int64_t>());
  std::unordered_map<std::int64_t, std::size_t> known;
  for (std::size_t i = 0; i < run.ids.size(); ++i) known[run.ids[i]] = i;

  for (std::size_t r = 0; r < ticks.rows.size(); ++r) {
    const auto& f = ticks.rows[r];
    const std::size_t ln = ticks.lines[r];
    auto num = [&](int c) { return parse_double(f[col[c]], ticks.file, ln, names[c]); };
    TickRow row;
    row.tick = parse_int(f[col[0]], ticks.file, ln, "tick");
    row.t = num(1);
    row.id = parse_int(f[col[2]], ticks.file, ln, "id");
    row.state = f[col[3]];
    row.alive = parse_int(f[col[4]], ticks.file, ln, "alive") != 0;
    for (int k = 0; k < 3; ++k) {
      row.r_o[k] = num(5 + k);
      row.v_o[k] = num(8 + k);
      row.u_o[k] = num(11 + k);
      row.tgt_o[k] = num(14 + k);
    }
    row.rank = col[17] >= 0 && !f[col[17]].empty() ? parse_int(f[col[17]], ticks.file, ln, "rank") : -1;
    if (run.tick_numbers.empty() || run.tick_numbers.back() != row.tick) {
      if (!run.tick_numbers.empty() && row.tick < run.tick_numbers.back())
        throw file_error(ticks.file, ln,
                         "tick " + std::to_string(row.tick) + " after tick " + std::to_string(run.tick_numbers.back()) +
                             " (rows must be in tick order)");
      run.tick_numbers.push_back(row.tick);
      run.tick_times.push_back(row.t);
      run.ticks.emplace_back();
    }
    if (!known.count(row.id)) {
      known[row.id] = run.ids.size();
      run.ids.push_back(row.id);
    }
    run.ticks.back().push_back(std::move(row));
  }

  if (fs::exists(run_dir / "events.csv")) {
    const CsvTable ev = read_csv(run_dir / "events.csv");
    if (ev.truncated) run.warnings.push_back("events.csv: the last row was cut and is not shown");
    const int ct = ev.column("t"), ci = ev.column("id"), ck = ev.column("kind"), cd = ev.column("detail");
    if (ct < 0 || ck < 0) throw file_error(ev.file, 1, "expected columns t,id,kind,detail");
    for (std::size_t r = 0; r < ev.rows.size(); ++r) {
      const auto& f = ev.rows[r];
      run.events.push_back(
          {parse_double(f[ct], ev.file, ev.lines[r], "t"), ci >= 0 ? f[ci] : "", f[ck], cd >= 0 ? f[cd] : ""});
    }
  }

  // vehicle.csv is written beside ticks.csv, row for row (same tick and id, same order).
  if (fs::exists(run_dir / "vehicle.csv")) {
    const CsvTable vt = read_csv(run_dir / "vehicle.csv");
    if (vt.truncated) run.warnings.push_back("vehicle.csv: the last row was cut and is not shown");
    const char* vnames[] = {"tick", "id", "roll", "pitch", "yaw", "thrust", "w1", "w2", "w3", "w4"};
    int vc[10];
    for (int c = 0; c < 10; ++c) {
      vc[c] = vt.column(vnames[c]);
      if (vc[c] < 0) throw file_error(vt.file, 1, std::string("missing column '") + vnames[c] + "'");
    }
    run.has_vehicle = true;
    std::size_t r = 0;
    for (auto& tick : run.ticks)
      for (TickRow& row : tick) {
        if (r >= vt.rows.size()) break;
        const auto& f = vt.rows[r];
        const std::size_t ln = vt.lines[r++];
        if (parse_int(f[vc[0]], vt.file, ln, "tick") != row.tick || parse_int(f[vc[1]], vt.file, ln, "id") != row.id)
          throw file_error(vt.file, ln,
                           "tick " + f[vc[0]] + ", id " + f[vc[1]] + " where ticks.csv has tick " +
                               std::to_string(row.tick) + ", id " + std::to_string(row.id) +
                               " (vehicle.csv follows ticks.csv row for row)");
        row.roll = parse_double(f[vc[2]], vt.file, ln, "roll");
        row.pitch = parse_double(f[vc[3]], vt.file, ln, "pitch");
        row.yaw = parse_double(f[vc[4]], vt.file, ln, "yaw");
        row.thrust = parse_double(f[vc[5]], vt.file, ln, "thrust");
        for (int m = 0; m < 4; ++m) row.rotor[m] = parse_double(f[vc[6 + m]], vt.file, ln, vnames[6 + m]);
      }
  }

  if (fs::exists(run_dir / "edges.csv")) {
    const CsvTable ed = read_csv(run_dir / "edges.csv");
    if (ed.truncated) run.warnings.push_back("edges.csv: the last row was cut and is not shown");
    const int ck = ed.column("tick"), ci = ed.column("i"), cj = ed.column("j");
    if (ck < 0 || ci < 0 || cj < 0) throw file_error(ed.file, 1, "expected columns tick,i,j");
    std::unordered_map<std::int64_t, std::size_t> index;
    for (std::size_t k = 0; k < run.tick_numbers.size(); ++k) index[run.tick_numbers[k]] = k;
    run.has_edges = true;
    run.edges.assign(run.ticks.size(), {});
    for (std::size_t r = 0; r < ed.rows.size(); ++r) {
      const auto& f = ed.rows[r];
      const auto k = parse_int(f[ck], ed.file, ed.lines[r], "tick");
      auto it = index.find(k);
      if (it == index.end()) continue;  // an edge of a tick without agent rows is not drawable
      run.edges[it->second].emplace_back(parse_int(f[ci], ed.file, ed.lines[r], "i"),
                                         parse_int(f[cj], ed.file, ed.lines[r], "j"));
    }
  }
  return run;
}

std::vector<Series> run_metrics(const RunData& run) {
  const bool indoor = run.meta.value("mode", std::string("outdoor")) == "indoor";
  const std::size_t T = run.ticks.size();
  auto make = [T](std::string key, std::string label, std::string unit, Series::Agg agg) {
    Series s{std::move(key), std::move(label), std::move(unit), agg, std::vector<double>(T, kNaN)};
    return s;
  };
  std::vector<Series> out;
  std::vector<const TickRow*> live;

  if (!indoor) {
    const double d_r = meta_param(run.meta, "d_r", 5.0);
    constexpr double kPi = 3.14159265358979323846;
    const double alpha_rad = meta_param(run.meta, "alpha_deg", 0.0) * kPi / 180.0;
    const auto leader = run.meta.contains("leader") ? run.meta["leader"].get<std::int64_t>() : -1;
    // The formation pattern of the mission (4.8-4.11), built by the agents' own code.
    const auto formation = agent::make_formation(std::max<int>(2, static_cast<int>(run.ids.size())), d_r, alpha_rad);
    std::unordered_map<std::int64_t, int> slot;  // follower id -> formation offset index
    Series nb_mean = make("nbr_dist_mean", "mean over nodes", "m", Series::Agg::Mean);
    Series nb_min = make("nbr_dist_min", "lowest node", "m", Series::Agg::Min);
    Series nb_max = make("nbr_dist_max", "highest node", "m", Series::Agg::Max);
    Series pair_min = make("min_pair_distance", "minimum inter-agent distance", "m", Series::Agg::Min);
    Series trk_mean = make("tracking_error_mean", "mean over following agents", "m", Series::Agg::Mean);
    Series trk_max = make("tracking_error_max", "worst following agent", "m", Series::Agg::Max);
    struct Node {
      const TickRow* row;
      int a, b;
    };
    std::vector<Node> nodes;
    for (std::size_t k = 0; k < T; ++k) {
      live.clear();
      const TickRow* lead = nullptr;
      for (const auto& row : run.ticks[k])
        if (row.alive && finite3(row.r_o)) {
          live.push_back(&row);
          if (row.id == leader) lead = &row;
        }
      pair_min.values[k] = min_pair_distance(live, d_r);
      if (!lead) continue;  // offsets are relative to the leader: undefined without it
      // Slot of a follower: the formation node nearest to its true offset from the leader when it
      // first reports FLOW (it stays in that slot).
      nodes.assign(1, Node{lead, 0, 0});
      double te_sum = 0.0, te_max = kNaN;
      int te_n = 0;
      for (const TickRow* row : live) {
        if (row->id == leader || row->state != "FLOW") continue;
        auto it = slot.find(row->id);
        if (it == slot.end()) {
          const Eigen::Vector2d off(row->r_o[0] - lead->r_o[0], row->r_o[1] - lead->r_o[1]);
          int best = -1;
          double best_d = std::numeric_limits<double>::infinity();
          for (std::size_t j = 0; j < formation.offsets.size(); ++j) {
            const double d = (formation.offsets[j].r_o - off).norm();
            if (d < best_d) best_d = d, best = static_cast<int>(j);
          }
          if (best < 0) continue;
          it = slot.emplace(row->id, best).first;
        }
        const auto& h = formation.offsets[static_cast<std::size_t>(it->second)];
        nodes.push_back({row, h.a, h.b});
        // Tracking error (Fig 4.24): distance to the position in formation, r_N + h_i (at the
        // leader's altitude); the agent's own target (tn,te,td) when the run wrote one.
        const std::array<double, 3> in_formation =
            finite3(row->tgt_o)
                ? row->tgt_o
                : std::array<double, 3>{lead->r_o[0] + h.r_o.x(), lead->r_o[1] + h.r_o.y(), lead->r_o[2]};
        const double e = dist3(row->r_o, in_formation);
        te_sum += e, ++te_n;
        te_max = std::isnan(te_max) ? e : std::max(te_max, e);
      }
      if (te_n) trk_mean.values[k] = te_sum / te_n, trk_max.values[k] = te_max;
      // Neighbour distance (Fig 4.21): for every node of the formation graph G_h in use, the mean
      // distance to the nodes whose slots are adjacent (hexagonal distance 1, (4.6)).
      // The six axial steps (da, db) with hex_distance(da, db) = 1, looked up in a slot index so a
      // tick costs O(nodes).
      static constexpr int kSteps[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, -1}, {-1, 1}};
      std::unordered_map<std::uint64_t, std::vector<std::size_t>> at_slot;
      for (std::size_t n = 0; n < nodes.size(); ++n) at_slot[pair_key(nodes[n].a, nodes[n].b)].push_back(n);
      double acc = 0.0, lo = kNaN, hi = kNaN;
      int n_with = 0;
      for (const Node& p : nodes) {
        double sum = 0.0;
        int cnt = 0;
        for (const auto& st : kSteps) {
          auto it = at_slot.find(pair_key(p.a + st[0], p.b + st[1]));
          if (it == at_slot.end()) continue;
          for (std::size_t qi : it->second) sum += dist3(p.row->r_o, nodes[qi].row->r_o), ++cnt;
        }
        if (!cnt) continue;
        const double avg = sum / cnt;
        acc += avg, ++n_with;
        lo = std::isnan(lo) ? avg : std::min(lo, avg);
        hi = std::isnan(hi) ? avg : std::max(hi, avg);
      }
      if (n_with) nb_mean.values[k] = acc / n_with, nb_min.values[k] = lo, nb_max.values[k] = hi;
    }
    out = {nb_mean, nb_min, nb_max, pair_min, trk_mean, trk_max};
  } else {
    const double d_n = meta_param(run.meta, "d_n", 1.0);
    std::vector<std::array<double, 4>> walls;
    if (run.meta.contains("walls") && run.meta["walls"].is_array())
      for (const auto& w : run.meta["walls"])
        if (w.is_array() && w.size() >= 4)
          walls.push_back({w[0].get<double>(), w[1].get<double>(), w[2].get<double>(), w[3].get<double>()});
    const WallIndex wall_index(walls);
    Series e_mean = make("edge_len_mean", "mean over edges of G_sigma", "m", Series::Agg::Mean);
    Series e_min = make("edge_len_min", "shortest edge", "m", Series::Agg::Min);
    Series e_max = make("edge_len_max", "longest edge", "m", Series::Agg::Max);
    Series pair_min = make("min_pair_distance", "minimum inter-agent distance", "m", Series::Agg::Min);
    Series w_min = make("wall_dist_min", "closest agent", "m", Series::Agg::Min);
    Series w_mean = make("wall_dist_mean", "mean over agents", "m", Series::Agg::Mean);
    Series rank_max = make("rank_max", "maximum rank", "", Series::Agg::Max);
    Series deg_mean = make("nbr_count_mean", "mean number of neighbours", "", Series::Agg::Mean);
    Series deg_min = make("nbr_count_min", "fewest neighbours", "", Series::Agg::Min);
    for (std::size_t k = 0; k < T; ++k) {
      live.clear();
      std::unordered_map<std::int64_t, const TickRow*> by_id;
      for (const auto& row : run.ticks[k])
        if (row.alive && finite3(row.r_o)) live.push_back(&row), by_id[row.id] = &row;
      if (live.empty()) continue;
      pair_min.values[k] = min_pair_distance(live, d_n);
      // Neighbours: the edges of G_sigma written by the run (5.2.5); without edges.csv, agents
      // closer than d_n.
      std::unordered_map<std::int64_t, int> degree;
      double esum = 0.0, elo = kNaN, ehi = kNaN;
      std::size_t ecount = 0;
      auto add_edge = [&](std::int64_t i, std::int64_t j, double d) {
        ++degree[i], ++degree[j], esum += d, ++ecount;
        elo = std::isnan(elo) ? d : std::min(elo, d);
        ehi = std::isnan(ehi) ? d : std::max(ehi, d);
      };
      if (run.has_edges) {
        for (const auto& [i, j] : run.edges[k]) {
          auto a = by_id.find(i), b = by_id.find(j);
          if (a != by_id.end() && b != by_id.end()) add_edge(i, j, dist3(a->second->r_o, b->second->r_o));
        }
      } else {
        for_each_close_pair(live, d_n,
                            [&](std::size_t i, std::size_t j, double d) { add_edge(live[i]->id, live[j]->id, d); });
      }
      if (ecount) e_mean.values[k] = esum / ecount, e_min.values[k] = elo, e_max.values[k] = ehi;
      deg_mean.values[k] = 2.0 * static_cast<double>(ecount) / static_cast<double>(live.size());
      int dmin = std::numeric_limits<int>::max();
      std::int64_t rmax = -1;
      double wsum = 0.0, wlo = kNaN;
      for (const TickRow* row : live) {
        auto it = degree.find(row->id);
        dmin = std::min(dmin, it == degree.end() ? 0 : it->second);
        rmax = std::max(rmax, row->rank);
        if (!walls.empty()) {
          const double dw = wall_index.distance(row->r_o[0], row->r_o[1]);
          wsum += dw;
          wlo = std::isnan(wlo) ? dw : std::min(wlo, dw);
        }
      }
      deg_min.values[k] = dmin;
      if (rmax >= 0) rank_max.values[k] = static_cast<double>(rmax);
      if (!walls.empty()) w_min.values[k] = wlo, w_mean.values[k] = wsum / static_cast<double>(live.size());
    }
    out = {e_mean, e_min, e_max, pair_min, w_min, w_mean, rank_max, deg_mean, deg_min};
  }
  Series n_live = make("live_agents", "live agents", "", Series::Agg::Min);
  for (std::size_t k = 0; k < T; ++k) {
    double c = 0;
    for (const auto& row : run.ticks[k]) c += row.alive ? 1 : 0;
    n_live.values[k] = c;
  }
  out.push_back(std::move(n_live));
  return out;
}

std::vector<DelayEstimate> following_delays(const RunData& run, double max_lag, std::size_t min_samples) {
  std::vector<DelayEstimate> out;
  if (run.meta.value("mode", std::string("outdoor")) == "indoor" || !run.meta.contains("leader")) return out;
  const auto leader = run.meta["leader"].get<std::int64_t>();
  const std::size_t T = run.ticks.size();
  const double Ts = meta_param(run.meta, "Ts", T > 1 ? run.tick_times[1] - run.tick_times[0] : 0.1);
  if (!(Ts > 0.0)) return out;
  // Horizontal command per agent and tick; NaN where the agent is not in the required state.
  std::unordered_map<std::int64_t, std::vector<std::array<double, 2>>> u;
  for (std::size_t k = 0; k < T; ++k)
    for (const auto& row : run.ticks[k]) {
      const bool use = row.alive && (row.id == leader ? row.state == "LEAD" : row.state == "FLOW");
      auto& series = u[row.id];
      if (series.empty()) series.assign(T, {kNaN, kNaN});
      if (use) series[k] = {row.u_o[0], row.u_o[1]};
    }
  auto lead = u.find(leader);
  if (lead == u.end()) return out;
  const auto max_l = static_cast<std::size_t>(std::floor(max_lag / Ts + 1e-9));
  for (const auto id : run.ids) {
    if (id == leader || !u.count(id)) continue;
    const auto& a = lead->second;
    const auto& b = u[id];
    DelayEstimate best{id, 0.0, -2.0, 0};
    for (std::size_t L = 0; L <= max_l && L < T; ++L) {
      double ab = 0.0, aa = 0.0, bb = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k + L < T; ++k) {
        const auto& x = a[k];
        const auto& y = b[k + L];
        if (std::isnan(x[0]) || std::isnan(y[0])) continue;
        ab += x[0] * y[0] + x[1] * y[1], aa += x[0] * x[0] + x[1] * x[1], bb += y[0] * y[0] + y[1] * y[1], ++n;
      }
      if (n < min_samples || aa <= 0.0 || bb <= 0.0) continue;
      const double c = ab / std::sqrt(aa * bb);
      if (c > best.correlation) best = {id, static_cast<double>(L) * Ts, c, n};
    }
    if (best.samples) out.push_back(best);
  }
  return out;
}

std::pair<std::vector<double>, std::vector<double>> downsample(const std::vector<double>& t,
                                                               const std::vector<double>& values, Series::Agg agg,
                                                               std::size_t max_points) {
  if (t.size() != values.size()) throw std::invalid_argument("downsample: t and values differ in length");
  if (max_points < 1) throw std::invalid_argument("downsample: max_points = 0");
  const std::size_t n = values.size();
  const std::size_t bucket = n <= max_points ? 1 : (n + max_points - 1) / max_points;
  std::vector<double> ot, ov;
  for (std::size_t b = 0; b < n; b += bucket) {
    const std::size_t end = std::min(n, b + bucket);
    double acc = kNaN;
    std::size_t cnt = 0;
    for (std::size_t i = b; i < end; ++i) {
      const double x = values[i];
      if (std::isnan(x)) continue;
      ++cnt;
      if (std::isnan(acc)) acc = x;
      else if (agg == Series::Agg::Min) acc = std::min(acc, x);
      else if (agg == Series::Agg::Max) acc = std::max(acc, x);
      else acc += x;
    }
    if (agg == Series::Agg::Mean && cnt) acc /= static_cast<double>(cnt);
    ot.push_back(t[b]);
    ov.push_back(acc);
  }
  return {ot, ov};
}

}  // namespace swarmnav::tools::report
