// Fuzz target: the report's readers of a run folder (tools/src/report_data.cpp): meta.json,
// summary.json, ticks.csv, events.csv and edges.csv, then the report data built from them.
// The input is split into files at lines "=== <file name>" (see corpus/run_folder/), written to a
// scratch folder of this process and read by report::load_run and report::run_report_data.
// Properties: a bad folder is a std::exception naming the file and line, never a crash, a
// sanitizer report (out-of-range casts included) or another exception type; every CSV row has as
// many fields as its header.
#include "fuzz_check.hpp"
#include "swarmnav/tools/report.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("swarmnav-fuzz-run-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

bool allowed(const std::string& name) {
  return name == "meta.json" || name == "summary.json" || name == "ticks.csv" || name == "events.csv" ||
         name == "edges.csv";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace rp = swarmnav::tools::report;
  const fs::path& dir = scratch();
  for (const char* f : {"meta.json", "summary.json", "ticks.csv", "events.csv", "edges.csv"}) fs::remove(dir / f);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  std::ofstream out;
  while (std::getline(in, line)) {
    if (line.rfind("=== ", 0) == 0) {
      out.close();
      const std::string name = line.substr(4);
      if (allowed(name)) out.open(dir / name, std::ios::binary);
      continue;
    }
    if (out.is_open()) out << line << (in.eof() ? "" : "\n");
  }
  out.close();
  try {
    const rp::CsvTable t = rp::read_csv(dir / "ticks.csv");
    for (const auto& row : t.rows) SWARMNAV_FUZZ_CHECK(row.size() == t.header.size(), "a row per header field");
    SWARMNAV_FUZZ_CHECK(t.rows.size() == t.lines.size(), "a line number per row");
  } catch (const std::exception&) {
  }
  try {
    const rp::RunData run = rp::load_run(dir);
    rp::ReportLimits limits;
    (void)rp::run_report_data(run, limits);
  } catch (const std::exception&) {
  }
  return 0;
}
