#pragma once
// Writes the run folder of docs/RUN-FOLDER.md: scenario.yaml, meta.json, ticks.csv, events.csv
// (and edges.csv indoors), summary.json. The one writer of run folders: every runner and sim node,
// outdoor and indoor, writes through it, so there is one CSV rule (RFC 4180 quoting, csv_field). Rows are written as
// they come and flushed at every flush() (the sim flushes once per simulated second and at the end), so a run that
// fails still leaves what it had written. Numbers use %.17g so that two runs can be compared bit for bit.
#include "swarmnav/core/messages.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>
#include <string>

namespace swarmnav::sim {

/// One row of ticks.csv.
struct TickRow {
  std::uint64_t tick = 0;
  double t = 0.0;
  core::AgentId id = 0;
  std::string state;  ///< INIT, FORM, FLOW, LEAD, STOP (outdoor), FOLLOW/LEAD (indoor)
  bool alive = true;
  core::Vec3 r_o = core::Vec3::Zero();
  core::Vec3 v_o = core::Vec3::Zero();
  core::Vec3 u_o = core::Vec3::Zero();
  std::optional<core::Vec3> target_o;  ///< empty cells when absent
  int rank = -1;
};

class RunWriter {
 public:
  /// Creates `dir` (and parents) and opens ticks.csv and events.csv (and edges.csv with `edges`)
  /// with their headers. Throws std::runtime_error naming the path when it cannot.
  explicit RunWriter(const std::string& dir, bool edges = false);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void write_text(const std::string& file, const std::string& content);  ///< e.g. scenario.yaml
  void write_json(const std::string& file, const nlohmann::json& j);     ///< e.g. meta.json, summary.json
  void tick_row(const TickRow& row);
  void event(const core::RunEvent& e);
  void event(double t, core::AgentId id, const std::string& kind, const std::string& detail);
  /// One row of edges.csv (tick, i, j); only when constructed with `edges`.
  void edge_row(std::uint64_t tick, core::AgentId i, core::AgentId j);
  void flush();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::FILE* ticks_ = nullptr;
  std::FILE* events_ = nullptr;
  std::FILE* edges_ = nullptr;
};

/// A CSV field: quoted (with doubled quotes) when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);

}  // namespace swarmnav::sim
