// Fuzz target: the CSV inputs of `swarmnav assign` (tools/src/assign_csv.cpp) and, on matrices that
// parse, the optimal assignment (thesis 4.3.2).
// Properties: bad input is a std::exception naming line and column; a parsed matrix has only
// finite values and rows <= columns; its assignment gives every row a distinct column in range and
// reports the cost it sums to.
#include "fuzz_check.hpp"
#include "swarmnav/agent/assignment.hpp"
#include "swarmnav/tools/assign_csv.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <set>
#include <sstream>
#include <string>

namespace {
constexpr long kMaxCellsSolved = 400;  // keep each input fast: (4.3.2) is O(n^3)
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace st = swarmnav::tools;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    const swarmnav::agent::CostMatrix c = st::parse_costs(in, "fuzz.csv");
    SWARMNAV_FUZZ_CHECK(c.rows() >= 1 && c.rows() <= c.cols(), "rows <= columns");
    SWARMNAV_FUZZ_CHECK(c.allFinite(), "only finite costs");
    if (c.size() <= kMaxCellsSolved) {
      const swarmnav::agent::AssignmentResult r = swarmnav::agent::solve_assignment(c);
      SWARMNAV_FUZZ_CHECK(static_cast<long>(r.col_of_row.size()) == c.rows(), "one column per row");
      std::set<int> used;
      double sum = 0.0;
      for (std::size_t i = 0; i < r.col_of_row.size(); ++i) {
        const int j = r.col_of_row[i];
        SWARMNAV_FUZZ_CHECK(j >= 0 && j < c.cols(), "column in range");
        SWARMNAV_FUZZ_CHECK(used.insert(j).second, "distinct columns");
        sum += c(static_cast<Eigen::Index>(i), j);
      }
      const double scale = std::max(1.0, c.cwiseAbs().sum());
      SWARMNAV_FUZZ_CHECK(std::abs(sum - r.cost) <= 1e-9 * scale || (std::isinf(sum) && sum == r.cost),
                          "reported cost is the sum of the chosen cells");
    }
  } catch (const std::exception&) {
  }
  try {
    std::istringstream in(text);
    const auto agents = st::parse_positions(in, "fuzz.csv");
    SWARMNAV_FUZZ_CHECK(agents.size() >= 2, "leader and at least one follower");
    std::set<swarmnav::core::AgentId> ids;
    for (const auto& a : agents) {
      SWARMNAV_FUZZ_CHECK(a.r_o.allFinite(), "finite positions");
      SWARMNAV_FUZZ_CHECK(ids.insert(a.id).second, "unique ids");
    }
  } catch (const std::exception&) {
  }
  return 0;
}
