#pragma once
// Rejected samples in the run folder (docs/RUN-FOLDER.md "summary.json: rejected"): each process of
// a DDS run writes its counts per cause (transport::DdsBus::rejections()) to
// logs/<process>.rejected.json while it runs and at its end, only once it has rejected something;
// the launcher adds them to summary.json after every process has stopped.
#include "swarmnav/transport/sample_check.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace swarmnav::process {

/// {"<cause>": count, ...} of the causes with a count > 0, and "total".
nlohmann::json rejection_json(const transport::RejectCounter::Counts& counts);

/// logs/<process>.rejected.json of one process, rewritten (atomically) when its counts grew, at most
/// once per second while it runs and always at update(counts, true) (its end). Nothing is written
/// while nothing was rejected, so the logs of a clean run are unchanged. path empty: never writes.
class RejectionsFile {
 public:
  explicit RejectionsFile(std::string path) : path_(std::move(path)) {}
  void update(const transport::RejectCounter::Counts& counts, bool final = false);

 private:
  std::string path_;
  std::uint64_t written_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

/// Adds "rejected": {"<process>": {...}, ...} to the JSON of summary_file from every
/// logs_dir/<process>.rejected.json; leaves the file as it is when there is none. Returns the
/// object added (empty when none).
nlohmann::json merge_rejections(const std::string& summary_file, const std::string& logs_dir);

}  // namespace swarmnav::process
