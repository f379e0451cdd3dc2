#pragma once
// `swarmnav report`: turns a run folder (docs/RUN-FOLDER.md), a study folder (runs.csv, study.json,
// optionally sweep.csv) or the controller responses into ONE self-contained HTML file: the viewer
// template of tools/report/ (embedded in the binary) plus the data as inline JSON. Nothing in the
// page is fetched; it opens from file:// without a network. docs/REPORT.md describes the page.
//
// The plotted series are computed here, in C++, from ticks.csv / edges.csv at full resolution and
// then reduced to at most ReportLimits::max_series_points per series by bucket aggregation that
// keeps the meaning of each series (a minimum stays the minimum of its bucket, a maximum the
// maximum, a mean the mean), so a bound read off a plot is the true bound of the run.
#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace swarmnav::tools::report {

/// Size limits of the embedded data, so that the report of a large run (200 agents x 2000 ticks
/// and beyond) stays a file a browser opens in about a second.
struct ReportLimits {
  std::size_t max_frames = 2000;                 ///< animation frames kept (every k-th tick), >= 2
  std::size_t max_agent_frames = 300000;         ///< agents x frames of the animation, >= 2
  std::size_t max_target_agent_frames = 100000;  ///< agents x frames up to which targets are embedded, >= 0
  std::size_t max_series_points = 2000;          ///< points per swarm metric series (bucketed), >= 2
  std::size_t max_agent_series_points = 150000;  ///< agents x points of the per-agent r, v, u plots, >= 2
  /// Throws std::invalid_argument naming the field and value when a limit is out of range.
  void validate() const;
};

/// A CSV file: header and rows of fields (RFC 4180 quoting: "a,b" and "" inside quotes).
struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;  ///< 1-based line number of each row, for error messages
  bool truncated = false;          ///< the last line was cut (no newline, fields missing) and dropped
  /// Index of the column named `name` (exact), or -1.
  int column(const std::string& name) const;
};
/// Reads a CSV file; throws std::runtime_error naming the file when it cannot be opened or a row
/// has a different number of fields than the header (except a cut, unterminated last line, which
/// is dropped and flagged: a run that stopped mid-write).
CsvTable read_csv(const std::filesystem::path& file);
/// read_csv of a stream; `file` names it in errors.
CsvTable parse_csv(std::istream& in, const std::filesystem::path& file);

/// One row of ticks.csv (docs/RUN-FOLDER.md). Missing numbers (empty target) are NaN.
struct TickRow {
  std::int64_t tick = 0;
  double t = 0.0;  ///< s, sim clock
  std::int64_t id = 0;
  std::string state;  ///< INIT, FORM, FLOW, LEAD, STOP, FOLLOW
  bool alive = true;
  std::array<double, 3> r_o{};    ///< m, world NED position
  std::array<double, 3> v_o{};    ///< m/s, world NED velocity
  std::array<double, 3> u_o{};    ///< m/s^2 outdoor, m per step indoor
  std::array<double, 3> tgt_o{};  ///< m, current target in the world frame, NaN when none
  std::int64_t rank = -1;         ///< indoor rank estimate (5.26), -1 outdoors
  /// vehicle.csv of the same tick and id (vehicle: quadrotor), NaN when the run has none.
  double roll = std::numeric_limits<double>::quiet_NaN();    ///< rad, ZYX Euler angle (3.2)
  double pitch = std::numeric_limits<double>::quiet_NaN();   ///< rad
  double yaw = std::numeric_limits<double>::quiet_NaN();     ///< rad
  double thrust = std::numeric_limits<double>::quiet_NaN();  ///< N, total rotor thrust (3.13)
  std::array<double, 4> rotor{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN()};  ///< rad/s, w_1..w_4
};

/// A run folder in memory. Rows are grouped per tick, ticks in increasing order.
struct RunData {
  nlohmann::json meta;                      ///< meta.json
  nlohmann::json summary;                   ///< summary.json, null when absent
  std::vector<std::int64_t> ids;            ///< agent ids (meta "agents", else in order of appearance)
  std::vector<std::int64_t> tick_numbers;   ///< k of each tick
  std::vector<double> tick_times;           ///< s, t of each tick
  std::vector<std::vector<TickRow>> ticks;  ///< rows of each tick
  struct Event {
    double t;
    std::string id, kind, detail;
  };
  std::vector<Event> events;  ///< events.csv
  bool has_edges = false;     ///< edges.csv present
  bool has_vehicle = false;   ///< vehicle.csv present (quadrotor runs): TickRow roll .. rotor filled
  std::vector<std::vector<std::pair<std::int64_t, std::int64_t>>> edges;  ///< per tick (index as ticks), ids i<j
  /// What the reader had to pass over (a cut last row of a run that stopped mid-write, no
  /// summary.json): shown in the report and printed by `swarmnav report`.
  std::vector<std::string> warnings;
};

/// Reads a run folder; throws std::runtime_error naming the file and line on malformed input.
RunData load_run(const std::filesystem::path& run_dir);

/// Parameter `key` of meta.json, top level or under "params"; `fallback` when absent.
double meta_param(const nlohmann::json& meta, const char* key, double fallback);

/// One swarm metric over time, full resolution: value NaN where undefined at a tick.
struct Series {
  std::string key;                                    ///< stable identifier, e.g. "min_pair_distance"
  std::string label;                                  ///< legend text
  std::string unit;                                   ///< axis unit
  enum class Agg { Min, Mean, Max } agg = Agg::Mean;  ///< how buckets are reduced when downsampling
  std::vector<double> values;                         ///< one per tick of RunData
};

/// Swarm metrics of the thesis figures, per tick (see docs/REPORT.md for the definitions):
/// outdoor (Figs 4.21, 4.22, 4.24) and indoor (Figs 5.14-5.17).
std::vector<Series> run_metrics(const RunData& run);

/// Fig 4.23 "following delay" of one follower: the lag of its horizontal command behind the
/// leader's. u_i(k) of a FLOW follower contains the leader's command as feed-forward, received
/// tau_com late (3.41-3.44), so the lag L maximising the normalised cross-correlation
///   c(L) = sum_k u_N(k).u_i(k+L) / sqrt(sum_k |u_N(k)|^2 sum_k |u_i(k+L)|^2)
/// over the ticks where the leader is LEAD and the follower FLOW estimates the delay.
struct DelayEstimate {
  std::int64_t id = 0;       ///< follower
  double lag = 0.0;          ///< s, argmax of c(L), L in ticks x Ts
  double correlation = 0.0;  ///< c at the lag, in [-1, 1]
  std::size_t samples = 0;   ///< ticks in the sum at that lag
};
/// One estimate per follower with at least `min_samples` ticks, lags 0..max_lag (s).
std::vector<DelayEstimate> following_delays(const RunData& run, double max_lag = 2.0, std::size_t min_samples = 50);

/// Bucket reduction of `values` (at times `t`) to at most `max_points` points; NaN are ignored
/// inside a bucket and a bucket of only NaN stays NaN. Returns {t of bucket start, value}.
std::pair<std::vector<double>, std::vector<double>> downsample(const std::vector<double>& t,
                                                               const std::vector<double>& values, Series::Agg agg,
                                                               std::size_t max_points);

/// m, Euclidean distance from point (n, e) to the segment (n1, e1)-(n2, e2).
double point_segment_distance(double n, double e, double n1, double e1, double n2, double e2);

/// Distance from a point to the closest of many wall segments (n1, e1, n2, e2), through a uniform
/// grid of the walls' bounding boxes searched ring by ring: exact (equal to the minimum over all
/// walls), +inf without walls.
class WallIndex {
 public:
  explicit WallIndex(std::vector<std::array<double, 4>> walls);
  double distance(double n, double e) const;  ///< m
  bool empty() const { return walls_.empty(); }

 private:
  std::vector<std::array<double, 4>> walls_;
  double n0_ = 0.0, e0_ = 0.0, cell_ = 1.0;
  long cols_ = 0, rows_ = 0;
  std::vector<std::vector<std::size_t>> cells_;  ///< row-major, wall indices
};

/// The JSON embedded in a run report (schema in docs/REPORT.md).
nlohmann::json run_report_data(const RunData& run, const ReportLimits& limits = {});

/// A study folder: DIR/runs.csv (+ study.json) and/or DIR/sweep.csv. Throws when neither exists.
nlohmann::json study_report_data(const std::filesystem::path& study_dir);

/// The controller figures 3.5-3.17 from agent::controller_figures(seed) (the real control code),
/// each as position/velocity/error and command plots with settling time and overshoot measured.
nlohmann::json controllers_report_data(std::uint64_t seed = 1);

enum class FolderKind { Run, Study };
/// Run folder (ticks.csv + meta.json) or study folder (runs.csv or sweep.csv); throws otherwise.
FolderKind detect_folder(const std::filesystem::path& dir);

/// The HTML page: viewer template with `data` inline (data["kind"] = "run" | "study" | ...).
std::string render_html(const nlohmann::json& data);

/// Report of a run or study folder as HTML; the run's warnings (RunData::warnings) are appended to
/// `warnings` when given.
std::string report_html(const std::filesystem::path& dir, const ReportLimits& limits = {},
                        std::vector<std::string>* warnings = nullptr);

/// Writes `html` to `file` (creating its folder); throws std::runtime_error when it cannot.
void write_file(const std::filesystem::path& file, const std::string& html);

/// Writes the report of `dir` to `out` (default dir/report.html); returns the path written. The
/// run's warnings are appended to `warnings` when given.
std::filesystem::path write_report(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& out,
                                   const ReportLimits& limits = {}, std::vector<std::string>* warnings = nullptr);

}  // namespace swarmnav::tools::report
