#pragma once
// What a run prints: the mission timeline of an outdoor summary, and the agents a readiness error
// names.
#include "swarmnav/core/messages.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace swarmnav::process {

/// Human-readable mission timeline and metrics of a summary (what `swarmnav run` prints).
std::string format_timeline(const nlohmann::json& summary);

/// The first `limit` of `ids` (in their order) that are not in `ready`, comma-separated; "" when
/// none is missing. What the sim's readiness error names.
std::string missing_ids(const std::vector<core::AgentId>& ids, const std::set<core::AgentId>& ready,
                        std::size_t limit = 20);

/// Adds (or replaces) `key` in the JSON object of `file` and writes it back in the run folder's
/// format (2-space indent, final newline). The sim process records with it the DDS topology in
/// meta.json and summary.json, and indoors why a run was interrupted. Throws std::runtime_error if
/// the file cannot be read.
void add_json_key(const std::string& file, const std::string& key, const nlohmann::json& value);

}  // namespace swarmnav::process
