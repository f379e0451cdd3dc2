// `swarmnav report DIR [--out FILE.html]`: one self-contained HTML report of a run or study folder.
#include "swarmnav/tools/command.hpp"
#include "swarmnav/tools/report.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace {
namespace fs = std::filesystem;
using namespace swarmnav::tools;

struct Options {
  std::string dir;
  std::string out;
  bool json = false;
  report::ReportLimits limits;
};

swarmnav::tools::CommandRegistrar reg{
    "report", "Write a self-contained HTML replay and plots of a run or study folder", [](CLI::App& app) {
      auto opts = std::make_shared<Options>();
      app.add_option("DIR", opts->dir, "run folder (ticks.csv, meta.json) or study folder (runs.csv, sweep.csv)")
          ->required();
      app.add_option("--out", opts->out, "HTML file to write (default DIR/report.html)");
      app.add_option("--max-frames", opts->limits.max_frames, "animation frames kept (every k-th tick)")
          ->capture_default_str();
      app.add_option("--max-agent-frames", opts->limits.max_agent_frames, "agents x frames kept in the animation")
          ->capture_default_str();
      app.add_option("--max-series-points", opts->limits.max_series_points, "points per plotted metric series")
          ->capture_default_str();
      app.add_flag("--json", opts->json, "print the result as JSON");
      app.callback([opts] {
        const fs::path dir(opts->dir);
        const auto kind = report::detect_folder(dir);
        const auto file = report::write_report(dir, opts->out.empty() ? std::nullopt : std::optional<fs::path>(opts->out),
                                               opts->limits);
        const auto bytes = fs::file_size(file);
        if (opts->json) {
          std::cout << nlohmann::json{{"out", file.string()}, {"bytes", bytes},
                                      {"kind", kind == report::FolderKind::Run ? "run" : "study"}}
                           .dump()
                    << "\n";
        } else {
          std::cout << "wrote " << file.string() << " (" << bytes / 1024 << " KiB)\n";
        }
      });
    }};

}  // namespace
