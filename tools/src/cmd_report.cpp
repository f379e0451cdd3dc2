// `swarmnav report DIR [--out FILE.html]`: one self-contained HTML report of a run or study folder.
// `swarmnav report --controllers [--out FILE.html]`: the controller figures 3.5-3.17.
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/report.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

namespace {
namespace fs = std::filesystem;
using namespace swarmnav::tools;

struct Options {
  std::string dir;
  std::string out;
  bool json = false;
  bool controllers = false;
  std::uint64_t seed = 1;
  report::ReportLimits limits;
};

}  // namespace

namespace swarmnav::tools {

void setup_report(CLI::App& app, int& code) {
  auto opts = std::make_shared<Options>();
  app.add_option("DIR", opts->dir, "run folder (ticks.csv, meta.json) or study folder (runs.csv, sweep.csv)");
  app.add_flag("--controllers", opts->controllers, "report the controller responses, Figs 3.5-3.17 (no DIR)");
  app.add_option("--seed", opts->seed, "noise seed of Figs 3.16-3.17 (with --controllers)")->capture_default_str();
  app.add_option("--out", opts->out, "HTML file to write (default DIR/report.html, controllers.html)");
  app.add_option("--max-frames", opts->limits.max_frames, "animation frames kept (every k-th tick)")
      ->capture_default_str();
  app.add_option("--max-agent-frames", opts->limits.max_agent_frames, "agents x frames kept in the animation")
      ->capture_default_str();
  app.add_option("--max-series-points", opts->limits.max_series_points, "points per plotted metric series")
      ->capture_default_str();
  app.add_flag("--json", opts->json, "print the result as JSON");
  app.callback([opts] {
    if (opts->controllers == !opts->dir.empty())
      throw std::invalid_argument("give either a run/study folder DIR or --controllers");
    if (opts->controllers) {
      const fs::path file = opts->out.empty() ? fs::path("controllers.html") : fs::path(opts->out);
      auto data = report::controllers_report_data(opts->seed);
      data["title"] = "controller responses";
      report::write_file(file, report::render_html(data));
      const auto bytes = fs::file_size(file);
      if (opts->json)
        std::cout << nlohmann::json{{"out", file.string()}, {"bytes", bytes}, {"kind", "controllers"}}.dump() << "\n";
      else std::cout << "wrote " << file.string() << " (" << bytes / 1024 << " KiB)\n";
      return;
    }
    const fs::path dir(opts->dir);
    const auto kind = report::detect_folder(dir);
    std::vector<std::string> warnings;
    const auto file = report::write_report(dir, opts->out.empty() ? std::nullopt : std::optional<fs::path>(opts->out),
                                           opts->limits, &warnings);
    for (const auto& w : warnings) std::cerr << "swarmnav report: warning: " << w << "\n";
    const auto bytes = fs::file_size(file);
    if (opts->json) {
      std::cout << nlohmann::json{{"out", file.string()},
                                  {"bytes", bytes},
                                  {"kind", kind == report::FolderKind::Run ? "run" : "study"},
                                  {"warnings", warnings}}
                       .dump()
                << "\n";
    } else {
      std::cout << "wrote " << file.string() << " (" << bytes / 1024 << " KiB)\n";
    }
  });
}

}  // namespace swarmnav::tools
