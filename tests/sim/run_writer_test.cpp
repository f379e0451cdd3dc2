// RunWriter: the files and formats of docs/RUN-FOLDER.md.
#include "swarmnav/sim/run_writer.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
using namespace swarmnav::sim;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(d);
  return d;
}

TEST(RunWriter, WritesHeaders) {
  const std::string d = fresh_dir("swarmnav_rw_headers");
  { RunWriter w(d); }
  EXPECT_EQ(read(d + "/ticks.csv"), "tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank\n");
  EXPECT_EQ(read(d + "/events.csv"), "t,id,kind,detail\n");
}

TEST(RunWriter, NumbersRoundTripBitForBit) {
  const std::string d = fresh_dir("swarmnav_rw_numbers");
  TickRow r;
  r.tick = 3;
  r.t = 0.30000000000000004;
  r.id = 7;
  r.state = "FORM";
  r.r_o = {0.1, -1.0 / 3.0, -4.000000000000001};
  {
    RunWriter w(d);
    w.tick_row(r);
  }
  std::istringstream in(read(d + "/ticks.csv"));
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  std::vector<std::string> cells;
  std::stringstream ls(line);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 17u);
  EXPECT_EQ(cells[0], "3");
  EXPECT_EQ(std::strtod(cells[1].c_str(), nullptr), r.t);
  EXPECT_EQ(cells[3], "FORM");
  EXPECT_EQ(cells[4], "1");
  EXPECT_EQ(std::strtod(cells[6].c_str(), nullptr), r.r_o.y());
  EXPECT_EQ(std::strtod(cells[7].c_str(), nullptr), r.r_o.z());
  EXPECT_EQ(cells[14], "");  // no target
  EXPECT_EQ(line.substr(line.size() - 3), ",-1");
}

TEST(RunWriter, NumbersAreFormattedAsPercent17g) {
  const std::string d = fresh_dir("swarmnav_rw_17g");
  TickRow r;
  r.t = 1e-7 / 3.0;
  r.r_o = {123456789.123, -0.0, 5e-300};
  r.v_o = {1.0, 0.1, 1e21};
  r.u_o = {-2.0, 2.0 / 3.0, 0.0};
  r.target_o = swarmnav::core::Vec3(0.5, -7.25, 1e-5);
  {
    RunWriter w(d);
    w.tick_row(r);
  }
  char expected[1024];
  std::snprintf(expected, sizeof expected,
                "0,%.17g,0,,1,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,-1\n", r.t,
                r.r_o.x(), r.r_o.y(), r.r_o.z(), r.v_o.x(), r.v_o.y(), r.v_o.z(), r.u_o.x(), r.u_o.y(), r.u_o.z(),
                r.target_o->x(), r.target_o->y(), r.target_o->z());
  const std::string all = read(d + "/ticks.csv");
  EXPECT_EQ(all.substr(all.find('\n') + 1), expected);
}

TEST(RunWriter, QuotesEventDetailsWithCommas) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
}

TEST(RunWriter, FailsClearlyOnUnwritableFolder) {
  EXPECT_THROW(RunWriter("/proc/swarmnav_cannot_be_here"), std::runtime_error);
}

}  // namespace
