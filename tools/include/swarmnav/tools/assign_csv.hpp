#pragma once
// The input files of `swarmnav assign` (thesis 4.3.2): a cost matrix, or agents' positions.
// Both are comma-separated, one record per line; blank lines and lines starting with '#' are
// ignored. Errors throw std::runtime_error "<name>: line L, column C: <what>".
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/core/messages.hpp"

#include <Eigen/Core>

#include <istream>
#include <string>
#include <vector>

namespace swarmnav::tools {

/// One agent of a --positions file.
struct AgentRow {
  core::AgentId id = 0;
  Eigen::Vector2d r_o = Eigen::Vector2d::Zero();  ///< m, world NED (north, east)
  int line = 0;                                   ///< 1-based line in the file
};

/// --costs: every record is one row of the matrix (rows = agents <= columns = tasks), all rows
/// with the same number of finite values. `name` names the input in errors.
agent::CostMatrix parse_costs(std::istream& in, const std::string& name);
/// parse_costs of the file `path`; throws when it cannot be opened.
agent::CostMatrix read_costs(const std::string& path);

/// --positions: optional header "id,north,east", then one agent per record, the leader first;
/// ids are integers 0..4294967295, unique; at least two agents.
std::vector<AgentRow> parse_positions(std::istream& in, const std::string& name);
/// parse_positions of the file `path`; throws when it cannot be opened.
std::vector<AgentRow> read_positions(const std::string& path);

}  // namespace swarmnav::tools
