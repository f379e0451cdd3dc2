#include "swarmnav/process/rejections.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace swarmnav::process {

namespace fs = std::filesystem;

nlohmann::json rejection_json(const transport::RejectCounter::Counts& counts) {
  nlohmann::json j = nlohmann::json::object();
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] == 0) continue;
    j[transport::to_string(static_cast<transport::RejectCause>(i))] = counts[i];
    total += counts[i];
  }
  j["total"] = total;
  return j;
}

void RejectionsFile::update(const transport::RejectCounter::Counts& counts, bool final) {
  if (path_.empty()) return;
  std::uint64_t total = 0;
  for (auto c : counts) total += c;
  const auto now = std::chrono::steady_clock::now();
  if (total == written_ || (!final && now - last_ < std::chrono::seconds(1))) return;
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) return;
    f << rejection_json(counts).dump(2) << "\n";
  }
  std::rename(tmp.c_str(), path_.c_str());
  written_ = total;
  last_ = now;
}

nlohmann::json merge_rejections(const std::string& summary_file, const std::string& logs_dir) {
  const std::string suffix = ".rejected.json";
  nlohmann::json all = nlohmann::json::object();
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(logs_dir, ec)) {
    const std::string name = f.path().filename().string();
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    std::ifstream in(f.path());
    try {
      all[name.substr(0, name.size() - suffix.size())] = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      all[name.substr(0, name.size() - suffix.size())] = "unreadable";
    }
  }
  if (all.empty()) return all;
  std::ifstream in(summary_file);
  if (!in) return all;
  nlohmann::json summary = nlohmann::json::parse(in);
  in.close();
  summary["rejected"] = all;
  std::ofstream out(summary_file, std::ios::trunc);
  out << summary.dump(2) << "\n";
  return all;
}

}  // namespace swarmnav::process
