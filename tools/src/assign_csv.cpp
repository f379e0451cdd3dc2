// The input files of `swarmnav assign` (tools/include/swarmnav/tools/assign_csv.hpp).
#include "swarmnav/tools/assign_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

namespace swarmnav::tools {

namespace {

struct CsvField {
  std::string text;
  int column = 0;  // 1-based
};

struct CsvLine {
  int number = 0;  // 1-based line number in the file
  std::vector<CsvField> fields;
};

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// The non-blank, non-comment ('#') lines of a comma-separated file.
std::vector<CsvLine> read_lines(std::istream& in) {
  std::vector<CsvLine> lines;
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    CsvLine parsed;
    parsed.number = number;
    std::size_t start = 0;
    int column = 1;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      parsed.fields.push_back(
          {trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)), column});
      if (comma == std::string::npos) break;
      start = comma + 1;
      ++column;
    }
    lines.push_back(std::move(parsed));
  }
  return lines;
}

[[noreturn]] void fail_at(const std::string& path, int line, int column, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: line {}, column {}: {}", path, line, column, what));
}

double parse_number(const std::string& path, int line, const CsvField& f, const char* what) {
  if (f.text.empty()) fail_at(path, line, f.column, fmt::format("empty field, expected {}", what));
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(f.text.c_str(), &end);
  if (end != f.text.c_str() + f.text.size() || errno == ERANGE)
    fail_at(path, line, f.column, fmt::format("'{}' is not {}", f.text, what));
  if (!std::isfinite(x)) fail_at(path, line, f.column, fmt::format("'{}' is not finite, expected {}", f.text, what));
  return x;
}

bool looks_numeric(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// --costs: every line is one row of the matrix; all rows have the same number of values.
std::ifstream open_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  return in;
}

}  // namespace

agent::CostMatrix parse_costs(std::istream& in, const std::string& path) {
  const std::vector<CsvLine> lines = read_lines(in);
  if (lines.empty()) throw std::runtime_error(path + ": no cost rows (empty file)");
  const std::size_t cols = lines.front().fields.size();
  agent::CostMatrix c(static_cast<Eigen::Index>(lines.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const CsvLine& l = lines[i];
    if (l.fields.size() != cols) {
      fail_at(path, l.number, static_cast<int>(std::min(l.fields.size(), cols)) + 1,
              fmt::format("{} values, expected {} as on line {}", l.fields.size(), cols, lines.front().number));
    }
    for (std::size_t j = 0; j < cols; ++j)
      c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          parse_number(path, l.number, l.fields[j], "a cost");
  }
  if (c.rows() > c.cols()) {
    throw std::runtime_error(
        fmt::format("{}: {} rows (agents) but only {} columns (tasks); every row needs its own "
                    "column",
                    path, c.rows(), c.cols()));
  }
  return c;
}

// --positions: optional header "id,north,east"; then one agent per line, the leader first.
std::vector<AgentRow> parse_positions(std::istream& in, const std::string& path) {
  std::vector<CsvLine> lines = read_lines(in);
  if (!lines.empty() && !looks_numeric(lines.front().fields.front().text)) {
    const CsvLine& h = lines.front();
    static const char* kHeader[3] = {"id", "north", "east"};
    for (int k = 0; k < 3; ++k) {
      std::string got = k < static_cast<int>(h.fields.size()) ? h.fields[k].text : "";
      std::transform(got.begin(), got.end(), got.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (got != kHeader[k]) fail_at(path, h.number, k + 1, fmt::format("header must be id,north,east, got '{}'", got));
    }
    if (h.fields.size() != 3) fail_at(path, h.number, 4, "header must be id,north,east");
    lines.erase(lines.begin());
  }
  std::vector<AgentRow> agents;
  std::map<core::AgentId, int> seen;  // id -> line
  for (const CsvLine& l : lines) {
    if (l.fields.size() != 3) {
      fail_at(path, l.number, static_cast<int>(std::min<std::size_t>(l.fields.size(), 3)) + 1,
              fmt::format("{} values, expected 3 (id,north,east)", l.fields.size()));
    }
    const CsvField& id_field = l.fields[0];
    errno = 0;
    char* end = nullptr;
    const unsigned long long id = std::strtoull(id_field.text.c_str(), &end, 10);
    if (id_field.text.empty() || !std::isdigit(static_cast<unsigned char>(id_field.text[0])) ||
        end != id_field.text.c_str() + id_field.text.size() || errno == ERANGE || id > 0xFFFFFFFFULL) {
      fail_at(path, l.number, id_field.column,
              fmt::format("'{}' is not an agent id (integer 0..4294967295)", id_field.text));
    }
    AgentRow a;
    a.id = static_cast<core::AgentId>(id);
    a.line = l.number;
    a.r_o = Eigen::Vector2d(parse_number(path, l.number, l.fields[1], "a north position in m"),
                            parse_number(path, l.number, l.fields[2], "an east position in m"));
    const auto [it, inserted] = seen.emplace(a.id, l.number);
    if (!inserted) fail_at(path, l.number, 1, fmt::format("agent id {} already given on line {}", a.id, it->second));
    agents.push_back(a);
  }
  if (agents.size() < 2) throw std::runtime_error(path + ": need the leader and at least one follower");
  return agents;
}

agent::CostMatrix read_costs(const std::string& path) {
  std::ifstream in = open_file(path);
  return parse_costs(in, path);
}

std::vector<AgentRow> read_positions(const std::string& path) {
  std::ifstream in = open_file(path);
  return parse_positions(in, path);
}

}  // namespace swarmnav::tools
