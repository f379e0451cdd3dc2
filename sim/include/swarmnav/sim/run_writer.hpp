#pragma once
// Writes the run folder of docs/RUN-FOLDER.md: scenario.yaml, meta.json, ticks.csv, events.csv
// (and edges.csv indoors, vehicle.csv with vehicle: quadrotor), summary.json. The one writer of run folders: every
// runner and sim node, outdoor and indoor, writes through it, so there is one CSV rule (RFC 4180 quoting, csv_field).
// Rows are written as they come and flushed at every flush() (the sim flushes once per simulated second and at the
// end), so a run that fails still leaves what it had written. Numbers use %.17g so that two runs can be compared bit
// for bit.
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

/// One row of vehicle.csv (vehicle: quadrotor only): the rigid body's attitude and rotors at the
/// time of the ticks.csv row of the same tick and id.
struct VehicleRow {
  std::uint64_t tick = 0;
  double t = 0.0;  ///< s, sim clock
  core::AgentId id = 0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  ///< rad, ZYX Euler angles of R_ob (3.2)
  double thrust = 0.0;                        ///< N, k_T sum(w_i^2) of the rotor speeds (3.13)
  double rotor[4] = {0.0, 0.0, 0.0, 0.0};     ///< rad/s, w_1..w_4 (3.12 numbering)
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
  /// One row of vehicle.csv; the file is created with its header at the first row (quadrotor runs).
  void vehicle_row(const VehicleRow& row);
  void flush();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::FILE* ticks_ = nullptr;
  std::FILE* events_ = nullptr;
  std::FILE* edges_ = nullptr;
  std::FILE* vehicle_ = nullptr;
};

/// A CSV field: quoted (with doubled quotes) when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);

}  // namespace swarmnav::sim
