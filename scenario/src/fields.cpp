// Parameter tables (Tables 4.3, 5.1, chapter 3 tuning, channel model) and small text helpers.
#include "fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace swarmnav::scenario::detail {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_incl ? v >= lo : v > lo;
  const bool hi_ok = hi_incl ? v <= hi : v < hi;
  return lo_ok && hi_ok;
}

std::string Range::text() const {
  if (hi == kInf) return std::string(lo_incl ? ">= " : "> ") + format_double(lo);
  if (lo == -kInf) return std::string(hi_incl ? "<= " : "< ") + format_double(hi);
  return std::string("in ") + (lo_incl ? "[" : "(") + format_double(lo) + ", " + format_double(hi) +
         (hi_incl ? "]" : ")");
}

Range positive() { return {0.0, kInf, false, false}; }
Range non_negative() { return {0.0, kInf, true, false}; }
Range open01() { return {0.0, 1.0, false, false}; }
Range period() { return {0.0, 1.0, false, true}; }

namespace {
using agent::ControlTuning;
using agent::IndoorParams;
using agent::OutdoorParams;
using core::ChannelParams;
}  // namespace

const std::vector<DoubleField<OutdoorParams>>& outdoor_fields() {
  static const std::vector<DoubleField<OutdoorParams>> f = {
      {"Ts", &OutdoorParams::Ts, period(), "s", "Table 4.3", "sampling period"},
      {"d_q", &OutdoorParams::d_q, positive(), "m", "Table 4.3", "quadrotor diameter; d_q < d_c (4.2)"},
      {"d_i", &OutdoorParams::d_i, positive(), "m", "Table 4.3",
       "initial spacing of the homes along East (default of agents.spacing)"},
      {"d_c", &OutdoorParams::d_c, positive(), "m", "Table 4.3", "collision-free distance; d_q < d_c < d_r (4.2)"},
      {"d_r", &OutdoorParams::d_r, positive(), "m", "Table 4.3", "formation spacing; d_c < d_r (4.2)"},
      {"alpha_deg", &OutdoorParams::alpha_deg, {-180.0, 180.0, true, true}, "deg", "Table 4.3", "formation yaw"},
      {"u_sat", &OutdoorParams::u_sat, positive(), "m/s^2", "Table 4.3", "command saturation"},
      {"v_sat", &OutdoorParams::v_sat, positive(), "m/s", "Table 4.3", "APF velocity saturation"},
      {"eps_r", &OutdoorParams::eps_r, positive(), "m", "Table 4.3", "control tolerance (arrival)"},
      {"delta_w_th", &OutdoorParams::delta_w_th, positive(), "m", "Table 4.3", "catch-up threshold Delta_W,th"},
      {"T_msg", &OutdoorParams::T_msg, positive(), "s", "Table 4.3", "swarm-map entry expiry (data storage time)"},
      {"T_ini", &OutdoorParams::T_ini, positive(), "s", "Table 4.3", "initialization delay"},
      {"T_fol", &OutdoorParams::T_fol, positive(), "s", "Table 4.3", "follower delay"},
      {"T_led", &OutdoorParams::T_led, positive(), "s", "Table 4.3", "leader delay"},
      {"T_del", &OutdoorParams::T_del, positive(), "s", "Table 4.3", "catch-up delay"},
      {"T_for", &OutdoorParams::T_for, positive(), "s", "Table 4.3", "formation delay"},
      {"T_end", &OutdoorParams::T_end, positive(), "s", "Table 4.3", "end delay"},
  };
  return f;
}

const std::vector<DoubleField<ControlTuning>>& control_fields() {
  static const std::vector<DoubleField<ControlTuning>> f = {
      {"p_v1", &ControlTuning::p_v1, open01(), "-", "3.2.3", "fast closed-loop pole of the velocity law"},
      {"p_v2", &ControlTuning::p_v2, open01(), "-", "3.2.3",
       "slow velocity pole compensated by the zero; p_v1 <= p_v2"},
      {"K_Wv", &ControlTuning::K_Wv, non_negative(), "s", "3.2.3", "anti-windup gain of the velocity law"},
      {"omega_r", &ControlTuning::omega_r, positive(), "rad/s", "3.2.4",
       "natural pulsation of the position poles; < 2*pi/Ts"},
      {"xi_r", &ControlTuning::xi_r, open01(), "-", "3.2.4", "damping of the position poles"},
      {"K_Wr", &ControlTuning::K_Wr, non_negative(), "s^2", "3.2.4", "anti-windup gain of the position law"},
      {"omega_t", &ControlTuning::omega_t, positive(), "rad/s", "3.2.5",
       "natural pulsation of the tracker poles; < 2*pi/Ts"},
      {"xi_t", &ControlTuning::xi_t, open01(), "-", "3.2.5", "damping of the tracker poles"},
      {"K_Wt", &ControlTuning::K_Wt, non_negative(), "s^2", "3.2.5", "anti-windup gain of the tracker law"},
      {"K_lim", &ControlTuning::K_lim, positive(), "1/s", "3.2.6", "velocity limiter gain (3.45); < 2/Ts"},
      {"eps_lim", &ControlTuning::eps_lim, non_negative(), "m/s", "3.2.6",
       "velocity below which the agent is held still (3 sigma of the velocity noise)"},
  };
  return f;
}

const std::vector<DoubleField<IndoorParams>>& indoor_fields() {
  static const std::vector<DoubleField<IndoorParams>> f = {
      {"Ts", &IndoorParams::Ts, period(), "s", "Table 5.1", "sampling period"},
      {"u_max", &IndoorParams::u_max, positive(), "m/step", "Table 5.1", "input bound of (5.1)"},
      {"d_c", &IndoorParams::d_c, positive(), "m", "Table 5.1", "collision-free distance (5.2); d_c < d_n"},
      {"d_o", &IndoorParams::d_o, positive(), "m", "Table 5.1", "obstacle-free distance (5.3)"},
      {"d_s", &IndoorParams::d_s, positive(), "m", "Table 5.1", "sensing range (5.7, 5.9); d_n < d_s"},
      {"d_l", &IndoorParams::d_l, non_negative(), "m", "Table 5.1", "line-of-sight clearance (5.8)"},
      {"d_n", &IndoorParams::d_n, positive(), "m", "Table 5.1", "neighbour maximum distance (5.12); d_c < d_n < d_s"},
      {"phi_d",
       &IndoorParams::phi_d,
       {0.0, 1.0 / std::sqrt(2.0), false, false},
       "-",
       "Table 5.1, (5.18)",
       "edge deactivation threshold, 0 < phi_d < 1/sqrt(2)"},
      {"u_sat", &IndoorParams::u_sat, positive(), "m/step", "Table 5.1, (5.30)",
       "follower input saturation; u_sat < u_max"},
      {"K_obs", &IndoorParams::K_obs, positive(), "m", "Table 5.1", "obstacle avoidance gain"},
      {"eps_obs", &IndoorParams::eps_obs, open01(), "-", "Table 5.1", "obstacle avoidance slope, 0 < eps << 1"},
      {"l_o", &IndoorParams::l_o, positive(), "m", "Table 5.1", "obstacle avoidance range; d_o < l_o"},
      {"K_col", &IndoorParams::K_col, positive(), "m", "Table 5.1", "collision avoidance gain"},
      {"eps_col", &IndoorParams::eps_col, open01(), "-", "Table 5.1", "collision avoidance slope, 0 < eps << 1"},
      {"l_c", &IndoorParams::l_c, positive(), "m", "Table 5.1", "collision avoidance range; d_c < l_c"},
      {"K_con", &IndoorParams::K_con, positive(), "m", "Table 5.1", "connectivity maintenance gain"},
      {"eps_con", &IndoorParams::eps_con, open01(), "-", "Table 5.1", "connectivity maintenance slope, 0 < eps << 1"},
      {"l_n", &IndoorParams::l_n, positive(), "m", "Table 5.1", "connectivity maintenance range; l_n < d_n"},
      {"K_com", &IndoorParams::K_com, positive(), "m", "Table 5.1", "compactness gain"},
      {"alpha_com", &IndoorParams::alpha_com, open01(), "-", "Table 5.1", "compactness level, 0 < alpha_com < 1"},
      {"K_led", &IndoorParams::K_led, positive(), "m", "Table 5.1", "leader traction gain"},
      {"alpha_lsat", &IndoorParams::alpha_lsat, open01(), "-", "Table 5.1, (5.43)",
       "leader input saturation level, 0 < alpha_lsat < 1"},
      {"alpha_lcon", &IndoorParams::alpha_lcon, open01(), "-", "Table 5.1, (5.43)",
       "leader connectivity level, 0 < alpha_lcon < 1"},
  };
  return f;
}

const std::vector<DoubleField<ChannelParams>>& channel_fields() {
  static const std::vector<DoubleField<ChannelParams>> f = {
      {"tau_com",
       &ChannelParams::tau_com,
       {0.0, kMaxChannelDelay, true, true},
       "s",
       "4.2, 4.5.3",
       "one-hop delay; delay to j = hops(i,j) * tau_com"},
      {"jitter",
       &ChannelParams::jitter,
       {0.0, kMaxChannelDelay, true, true},
       "s",
       "swarmnav",
       "std-dev of a Gaussian added to each delivery delay"},
      {"d_com", &ChannelParams::d_com, positive(), "m", "4.2, 4.4.1", "one-hop communication range"},
      {"loss", &ChannelParams::loss, {0.0, 1.0, true, false}, "-", "swarmnav", "probability a message is lost"},
      {"burst_length",
       &ChannelParams::burst_length,
       {1.0, kInf, true, false},
       "messages",
       "swarmnav",
       "mean length of a loss burst (Gilbert-Elliott); 1 = independent losses"},
  };
  return f;
}

const std::vector<DoubleField<sim::QuadrotorParams>>& quadrotor_fields() {
  using sim::QuadrotorParams;
  static const std::vector<DoubleField<QuadrotorParams>> f = {
      {"mass", &QuadrotorParams::mass, positive(), "kg", "3.1.3, docs/FIDELITY.md", "mass m (3.5)"},
      {"J_xx", &QuadrotorParams::J_xx, positive(), "kg m^2", "3.1.3, docs/FIDELITY.md", "roll inertia (3.7)"},
      {"J_yy", &QuadrotorParams::J_yy, positive(), "kg m^2", "3.1.3, docs/FIDELITY.md", "pitch inertia (3.7)"},
      {"J_zz", &QuadrotorParams::J_zz, positive(), "kg m^2", "3.1.3, docs/FIDELITY.md", "yaw inertia (3.7)"},
      {"d", &QuadrotorParams::d, positive(), "m", "3.1.5, docs/FIDELITY.md", "arm length, centre to rotor axis (3.12)"},
      {"k_T", &QuadrotorParams::k_T, positive(), "N s^2/rad^2", "3.1.4, docs/FIDELITY.md",
       "rotor thrust coefficient (3.9)"},
      {"k_D", &QuadrotorParams::k_D, positive(), "N m s^2/rad^2", "3.1.4, docs/FIDELITY.md",
       "rotor drag-torque coefficient (3.11)"},
      {"rotor_min", &QuadrotorParams::rotor_min, non_negative(), "rad/s", "swarmnav",
       "lowest rotor speed; < rotor_max"},
      {"rotor_max", &QuadrotorParams::rotor_max, positive(), "rad/s", "swarmnav",
       "highest rotor speed; above the hover speed"},
      {"tau_motor", &QuadrotorParams::tau_motor, non_negative(), "s", "3.1.5, swarmnav",
       "first-order rotor lag; 0 = instant rotors as the thesis assumes"},
      {"tilt_max_deg",
       &QuadrotorParams::tilt_max_deg,
       {0.0, 90.0, false, false},
       "deg",
       "3.2.2, swarmnav",
       "roll and pitch reference limit"},
      {"K_att", &QuadrotorParams::K_att, positive(), "1/s", "3.2.1, swarmnav", "attitude P gain, roll and pitch"},
      {"K_att_yaw", &QuadrotorParams::K_att_yaw, positive(), "1/s", "3.2.1, swarmnav", "attitude P gain, yaw"},
      {"K_rate_p", &QuadrotorParams::K_rate_p, positive(), "1/s", "3.2.1, swarmnav", "body-rate P gain"},
      {"K_rate_i", &QuadrotorParams::K_rate_i, non_negative(), "1/s^2", "3.2.1, swarmnav", "body-rate I gain"},
      {"K_rate_d", &QuadrotorParams::K_rate_d, non_negative(), "-", "3.2.1, swarmnav",
       "body-rate D gain on the measured rate derivative"},
      {"rate_int_max", &QuadrotorParams::rate_int_max, non_negative(), "rad", "swarmnav",
       "clamp of each body-rate error integral (anti-windup)"},
      {"h", &QuadrotorParams::h, positive(), "s", "swarmnav", "RK4 sub-step; outdoor.Ts / h an integer"},
  };
  return f;
}

int Origin::line_of(const std::string& key) const {
  std::string k = key;
  while (!k.empty()) {
    auto it = lines.find(k);
    if (it != lines.end()) return it->second;
    const auto cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k.resize(cut);
  }
  return 0;
}

std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string format_vec(const double* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) {
    if (i) out += ", ";
    out += format_double(v[i]);
  }
  return out + "]";
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                             std::tolower(static_cast<unsigned char>(b[j - 1]))
                                         ? 0
                                         : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // A typo: at most a third of the word's letters wrong (at least 1, so "ts" finds "Ts").
  const int limit = std::max<int>(1, static_cast<int>(word.size()) / 3);
  return best_d <= limit ? best : std::string();
}

}  // namespace swarmnav::scenario::detail
