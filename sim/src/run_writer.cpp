#include "swarmnav/sim/run_writer.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace swarmnav::sim {
namespace {

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::setvbuf(f, nullptr, _IOFBF, 1 << 20);  // rows come by the thousand per tick indoors
  return f;
}

// ",<x>" formatted exactly as printf's %.17g (std::to_chars general/17 gives the same characters,
// checked in tests/sim/run_writer_test.cpp), several times faster.
char* put_number(char* p, char* end, double x) {
  *p++ = ',';
  return std::to_chars(p, end, x, std::chars_format::general, 17).ptr;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

RunWriter::RunWriter(const std::string& dir, bool edges) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create run folder " + dir + ": " + ec.message());
  ticks_ = open_or_throw(dir + "/ticks.csv");
  events_ = open_or_throw(dir + "/events.csv");
  std::fputs("tick,t,id,state,alive,rn,re,rd,vn,ve,vd,un,ue,ud,tn,te,td,rank\n", ticks_);
  std::fputs("t,id,kind,detail\n", events_);
  if (edges) {
    edges_ = open_or_throw(dir + "/edges.csv");
    std::fputs("tick,i,j\n", edges_);
  }
}

RunWriter::~RunWriter() {
  if (ticks_) std::fclose(ticks_);
  if (events_) std::fclose(events_);
  if (edges_) std::fclose(edges_);
  if (vehicle_) std::fclose(vehicle_);
}

void RunWriter::write_text(const std::string& file, const std::string& content) {
  const std::string path = dir_ + "/" + file;
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

void RunWriter::write_json(const std::string& file, const nlohmann::json& j) { write_text(file, j.dump(2) + "\n"); }

void RunWriter::tick_row(const TickRow& r) {
  char buf[640];
  char* const end = buf + sizeof buf;
  char* p = buf + std::snprintf(buf, 96, "%llu", static_cast<unsigned long long>(r.tick));
  p = put_number(p, end, r.t);
  p += std::snprintf(p, 96, ",%u,%.16s,%d", r.id, r.state.c_str(), r.alive ? 1 : 0);
  for (int a = 0; a < 3; ++a) p = put_number(p, end, r.r_o[a]);
  for (int a = 0; a < 3; ++a) p = put_number(p, end, r.v_o[a]);
  for (int a = 0; a < 3; ++a) p = put_number(p, end, r.u_o[a]);
  if (r.target_o) {
    for (int a = 0; a < 3; ++a) p = put_number(p, end, (*r.target_o)[a]);
  } else {
    *p++ = ',';
    *p++ = ',';
    *p++ = ',';
  }
  p += std::snprintf(p, 32, ",%d\n", r.rank);
  std::fwrite(buf, 1, static_cast<std::size_t>(p - buf), ticks_);
}

void RunWriter::event(const core::RunEvent& e) { event(e.t, e.id, e.kind, e.detail); }

void RunWriter::event(double t, core::AgentId id, const std::string& kind, const std::string& detail) {
  std::fprintf(events_, "%.17g,%u,%s,%s\n", t, id, csv_field(kind).c_str(), csv_field(detail).c_str());
}

void RunWriter::edge_row(std::uint64_t tick, core::AgentId i, core::AgentId j) {
  if (edges_) std::fprintf(edges_, "%llu,%u,%u\n", static_cast<unsigned long long>(tick), i, j);
}

void RunWriter::vehicle_row(const VehicleRow& r) {
  if (!vehicle_) {
    vehicle_ = open_or_throw(dir_ + "/vehicle.csv");
    std::fputs("tick,t,id,roll,pitch,yaw,thrust,w1,w2,w3,w4\n", vehicle_);
  }
  char buf[512];
  char* const end = buf + sizeof buf;
  char* p = buf + std::snprintf(buf, 96, "%llu", static_cast<unsigned long long>(r.tick));
  p = put_number(p, end, r.t);
  p += std::snprintf(p, 32, ",%u", r.id);
  for (double x : {r.roll, r.pitch, r.yaw, r.thrust, r.rotor[0], r.rotor[1], r.rotor[2], r.rotor[3]})
    p = put_number(p, end, x);
  *p++ = '\n';
  std::fwrite(buf, 1, static_cast<std::size_t>(p - buf), vehicle_);
}

void RunWriter::flush() {
  std::fflush(ticks_);
  std::fflush(events_);
  if (edges_) std::fflush(edges_);
  if (vehicle_) std::fflush(vehicle_);
}

}  // namespace swarmnav::sim
