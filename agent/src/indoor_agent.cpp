#include "swarmnav/agent/indoor_agent.hpp"

#include <algorithm>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmnav::agent {
namespace {

[[noreturn]] void bad(const char* field, double value, const char* range) {
  std::ostringstream os;
  os << "indoor parameter '" << field << "' = " << value << " is out of range: " << range;
  throw std::invalid_argument(os.str());
}

void check(bool ok, const char* field, double value, const char* range) {
  if (!ok || !std::isfinite(value)) bad(field, value, range);
}

// Hyperbolic profile shared by (5.34), (5.36), (5.38): with x in [0, 1] the normalised distance
// from the end where the force is strongest, eps ((1 + eps) / (x + eps) - 1) is 1 at x = 0 and 0 at
// x = 1; eps sets the curvature (small eps: steep near x = 0, flat elsewhere).
double hyperbola(double x, double eps) { return eps * ((1.0 + eps) / (x + eps) - 1.0); }

}  // namespace

const char* to_string(SigmaAgreement a) { return a == SigmaAgreement::Own ? "own" : "either"; }
const char* to_string(LeafCompactness a) { return a == LeafCompactness::Thesis ? "thesis" : "attract"; }

void validate_indoor_params(const IndoorParams& p) {
  check(p.Ts > 0.0 && p.Ts <= 1.0, "Ts", p.Ts, "(0, 1] s");
  check(p.u_max > 0.0, "u_max", p.u_max, "> 0 m");
  check(p.d_c > 0.0, "d_c", p.d_c, "> 0 m");
  check(p.d_o > 0.0, "d_o", p.d_o, "> 0 m");
  check(p.d_l >= 0.0, "d_l", p.d_l, ">= 0 m");
  check(p.d_n > p.d_c && p.d_n < p.d_s, "d_n", p.d_n, "(d_c, d_s)");
  check(p.d_s > p.d_n, "d_s", p.d_s, "> d_n");
  check(p.phi_d > 0.0 && p.phi_d < 1.0, "phi_d", p.phi_d, "(0, 1)");
  check(p.u_sat > 0.0 && p.u_sat <= p.u_max, "u_sat", p.u_sat, "(0, u_max]");
  check(p.K_obs >= 0.0, "K_obs", p.K_obs, ">= 0 m");
  check(p.eps_obs > 0.0, "eps_obs", p.eps_obs, "> 0");
  check(p.l_o > p.d_o, "l_o", p.l_o, "> d_o");
  check(p.K_col >= 0.0, "K_col", p.K_col, ">= 0 m");
  check(p.eps_col > 0.0, "eps_col", p.eps_col, "> 0");
  check(p.l_c > p.d_c, "l_c", p.l_c, "> d_c");
  check(p.K_con >= 0.0, "K_con", p.K_con, ">= 0 m");
  check(p.eps_con > 0.0, "eps_con", p.eps_con, "> 0");
  check(p.l_n > 0.0 && p.l_n < p.d_n, "l_n", p.l_n, "(0, d_n)");
  check(p.K_com >= 0.0, "K_com", p.K_com, ">= 0 m");
  check(p.alpha_com > 0.0 && p.alpha_com <= 1.0, "alpha_com", p.alpha_com, "(0, 1]");
  check(p.K_led >= 0.0, "K_led", p.K_led, ">= 0 m");
  check(p.alpha_lsat > 0.0 && p.alpha_lsat <= 1.0, "alpha_lsat", p.alpha_lsat, "(0, 1]");
  check(p.alpha_lcon > 0.0 && p.alpha_lcon <= 1.0, "alpha_lcon", p.alpha_lcon, "(0, 1]");
  check(p.failover == Failover::None || p.failover == Failover::Elect, "failover", static_cast<double>(p.failover),
        "none (0) or elect (1)");
  check(p.T_lost > 0.0 && p.T_lost <= 60.0, "T_lost", p.T_lost, "(0, 60] s");
  check(p.T_settle > 0.0 && p.T_settle <= 60.0, "T_settle", p.T_settle, "(0, 60] s");
  check(p.T_mem > 0.0 && p.T_mem <= 600.0, "T_mem", p.T_mem, "(0, 600] s");
}

// (5.34) with x = (z - d_o) / (l_o - d_o): psi_obs(d_o) = -K_obs, psi_obs(l_o) = 0.
double psi_obs(double z, const IndoorParams& p) {
  if (!(z <= p.l_o)) return 0.0;  // also NaN
  const double x = std::max(0.0, (z - p.d_o) / (p.l_o - p.d_o));
  return -p.K_obs * hyperbola(x, p.eps_obs);
}

namespace {
// (5.36) with x = (z - d_c) / (l_c - d_c): psi_col(d_c) = -K_col, psi_col(l_c) = 0. Forced inline
// into the follower's neighbour loop (as a call it made the loop keep its sum w in memory).
[[gnu::always_inline]] inline double psi_col_inline(double z, const IndoorParams& p) {
  if (!(z <= p.l_c)) return 0.0;
  const double x = std::max(0.0, (z - p.d_c) / (p.l_c - p.d_c));
  return -p.K_col * hyperbola(x, p.eps_col);
}
}  // namespace

double psi_col(double z, const IndoorParams& p) { return psi_col_inline(z, p); }

// (5.38) with x = (d_n - z) / (d_n - l_n): psi_con(l_n) = 0, psi_con(d_n) = K_con (attractive).
double psi_con(double z, const IndoorParams& p) {
  if (!(z >= p.l_n && z <= p.d_n)) return 0.0;
  const double x = (p.d_n - z) / (p.d_n - p.l_n);
  return p.K_con * hyperbola(x, p.eps_con);
}

// (5.40): zero at z = d_c + alpha_com (d_n - d_c), the compactness set point.
double psi_com(double z, const IndoorParams& p) {
  if (!(z >= p.d_c && z <= p.d_n)) return 0.0;
  return p.K_com * ((z - p.d_c) / (p.alpha_com * (p.d_n - p.d_c)) - 1.0);
}

// (5.42)
double psi_led(double z, const IndoorParams& p) { return p.K_led * z; }

// (5.17): p^T H q with H = [0 -1; 1 0] is p_y q_x - p_x q_y.
double phi(const Vec2& p, const Vec2& q) {
  const double qq = q.squaredNorm();
  if (!(qq > 0.0)) return 0.0;
  return (p.y() * q.x() - p.x() * q.y()) / qq;
}

// (5.30)
Vec2 saturate(const Vec2& w, double u_sat) {
  if (!w.allFinite()) return Vec2::Zero();
  const double nw = w.norm();
  if (nw > u_sat) return w * (u_sat / nw);
  return w;
}

namespace {

// edge_activation for n <= 64 neighbours, one bit per neighbour. The n x n table of squared
// distances of the general path is not built: for each edge (i, j) one pass over the neighbours m,
// with their coordinates in two flat arrays (x, y), forms |r_m - r_j|^2 and tests (5.15) and (5.16)
// together, two neighbours per SSE2 step. The values are the general path's bit for bit:
// |r_m - r_j|^2 = dx dx + dy dy with dx = fl(x_m - x_j) (the table's fl(x_j - x_m) = -dx squares to
// the same number; no FMA in the baseline x86-64 instruction set, so no contraction), |r_mi|^2 is
// Eigen's squaredNorm (x x + y y), phi (5.17) the same expression with the same divisor |r_ji|^2.
// The pair distances of (5.21) are formed on demand by the same expression (only edges with
// witnesses on both sides and no flat triangle get there).
constexpr std::size_t kMaskBits = 64;

void edge_activation_masked(const Vec2* r_rel, std::size_t n, double phi_d, std::uint8_t* sigma_out) {
  // Padded to an even length; the pad's |r|^2 = +inf never passes (5.15).
  alignas(16) double x[kMaskBits], y[kMaskBits], s2[kMaskBits];
  const std::size_t n_pad = (n + 1) & ~std::size_t{1};
  std::size_t m0 = 0;
#if defined(__SSE2__)
  // Two neighbours per step with 16-byte stores: the pass below loads 16 bytes at a time, and a load
  // that spans two recent 8-byte stores cannot be forwarded from the store buffer (it stalls).
  for (; m0 + 2 <= n; m0 += 2) {
    const __m128d a = _mm_loadu_pd(r_rel[m0].data()), b = _mm_loadu_pd(r_rel[m0 + 1].data());
    const __m128d vx = _mm_unpacklo_pd(a, b), vy = _mm_unpackhi_pd(a, b);
    _mm_store_pd(&x[m0], vx);
    _mm_store_pd(&y[m0], vy);
    _mm_store_pd(&s2[m0], _mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy)));  // |r_mi|^2 = x x + y y
  }
#endif
  for (std::size_t m = m0; m < n_pad; ++m) {
    const bool pad = m >= n;
    x[m] = pad ? 0.0 : r_rel[m].x();
    y[m] = pad ? 0.0 : r_rel[m].y();
    s2[m] = pad ? std::numeric_limits<double>::infinity() : r_rel[m].squaredNorm();  // |r_mi|^2
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double xj = x[j], yj = y[j], d_ij2 = s2[j];  // |r_ji|^2
    // A_ij ∩ B_ij (5.15-5.16) as a bit mask: |r_mi|^2 < |r_ji|^2 and |r_mj|^2 < |r_ji|^2 (strict; m = j
    // never qualifies, |r_ji|^2 < |r_ji|^2 is false).
    std::uint64_t mask = 0;
    std::size_t m = 0;
#if defined(__SSE2__)
    {
      // _mm_cmplt_pd is the ordered a < b of the scalar code (false on NaN).
      const __m128d vx = _mm_set1_pd(xj), vy = _mm_set1_pd(yj), vd = _mm_set1_pd(d_ij2);
      for (; m < n_pad; m += 2) {
        const __m128d dx = _mm_sub_pd(_mm_load_pd(&x[m]), vx);
        const __m128d dy = _mm_sub_pd(_mm_load_pd(&y[m]), vy);
        const __m128d dmj2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));  // |r_mj|^2
        const __m128d in_a = _mm_cmplt_pd(_mm_load_pd(&s2[m]), vd);               // (5.15)
        const __m128d in_b = _mm_cmplt_pd(dmj2, vd);                              // (5.16)
        mask |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_and_pd(in_a, in_b))) << m;
      }
    }
#endif
    for (; m < n; ++m) {
      const double dx = x[m] - xj, dy = y[m] - yj;
      mask |= static_cast<std::uint64_t>((s2[m] < d_ij2) & (dx * dx + dy * dy < d_ij2)) << m;  // (5.15), (5.16)
    }
    // sigma_ij = 0 iff (5.18) holds for some witness or (5.21) for some pair of C_ij x D_ij: a
    // property of the sets, so the order of the tests only decides when the answer is known.
    // First every witness's phi (5.17): rule 1 on the way, and its side as two bit masks (C: phi
    // < 0, D: phi > 0; phi = 0 is in neither); then (5.21) over the pairs of C x D.
    //
    // phi = fl(num / |r_ji|^2) with num = y_m x_j - x_m y_j. The division is decided without being
    // done when |num| is clearly away from phi_d |r_ji|^2: with b = fl(phi_d |r_ji|^2) and the
    // relative margin 1e-12 (far above the unit round-off 2^-53 of the three roundings involved),
    // |num| < b (1 - 1e-12) gives |num| / |r_ji|^2 < phi_d (1 - 1e-12 + 3 2^-53), so its rounding
    // fl(.) < phi_d: (5.18) holds; |num| > b (1 + 1e-12) gives fl(.) > phi_d: it does not, and phi's
    // sign is num's (phi is not 0 there). In the band between, or when b is not a normal number far
    // from under/overflow, phi is computed as the definition does. Same decisions, bit for bit.
    bool off = false;
    std::uint64_t c_mask = 0, d_mask = 0;
    const double b = phi_d * d_ij2;
    const bool filter = b > 1e-280 && b < 1e280;
    const double b_lo = b * (1.0 - 1e-12), b_hi = b * (1.0 + 1e-12);
    while (mask != 0) {
      const std::size_t w = static_cast<std::size_t>(__builtin_ctzll(mask));
      mask &= mask - 1;
      const double num = y[w] * xj - x[w] * yj;
      const double a = std::abs(num);
      bool flat, neg, pos;
      if (filter && a < b_lo) {
        flat = true;
        neg = pos = false;
      } else if (filter && a > b_hi) {
        flat = false;
        neg = num < 0.0;
        pos = num > 0.0;
      } else {
        const double f = num / d_ij2;  // phi(r_mi, r_ji) (5.17); d_ij2 > 0 here
        flat = std::abs(f) < phi_d;
        neg = f < 0.0;
        pos = f > 0.0;
      }
      if (flat) {  // (5.18)
        off = true;
        break;
      }
      c_mask |= static_cast<std::uint64_t>(neg) << w;  // (5.19): phi < 0
      d_mask |= static_cast<std::uint64_t>(pos) << w;  // (5.20): phi > 0
    }
    if (!off && d_mask != 0) {
      for (std::uint64_t cm = c_mask; cm != 0 && !off; cm &= cm - 1) {
        const std::size_t c = static_cast<std::size_t>(__builtin_ctzll(cm));
        for (std::uint64_t dm = d_mask; dm != 0; dm &= dm - 1) {
          const std::size_t d = static_cast<std::size_t>(__builtin_ctzll(dm));
          const double dx = x[d] - x[c], dy = y[d] - y[c];
          if (dx * dx + dy * dy < d_ij2) {  // (5.21): |r_nm| < |r_ji|
            off = true;
            break;
          }
        }
      }
    }
    sigma_out[j] = off ? 0 : 1;  // (5.22)
  }
}

}  // namespace

void edge_activation(const Vec2* r_rel, std::size_t n, double phi_d, std::uint8_t* sigma_out) {
  if (n <= kMaskBits) {
    edge_activation_masked(r_rel, n, phi_d, sigma_out);
    return;
  }
  // More than 64 neighbours. Every squared distance the rules compare is computed once: |r_mi|^2
  // per neighbour (|r_ji|^2 is the same number for m = j) and |r_m - r_q|^2 per unordered pair, in
  // a symmetric table (fl(a - b) = -fl(b - a), so either order gives the same bits as the
  // expressions of (5.15), (5.16) and (5.21)). Per edge (i, j): the witnesses m of A_ij ∩ B_ij
  // (m closer to both i and j than the edge is long), visited in index order. Rule 1 (5.18)
  // deactivates on the first flat triangle; rule 2 needs one witness from each side of the edge,
  // so each new witness is tested against the earlier ones of the other side.
  thread_local std::vector<double> nd2;  // |r_mi|^2 by neighbour
  thread_local std::vector<double> pd2;  // |r_m - r_q|^2, n x n, symmetric, 0 on the diagonal
  thread_local std::vector<std::size_t> wit;
  thread_local std::vector<double> wit_phi;
  nd2.resize(n);
  pd2.resize(n * n);
  for (std::size_t m = 0; m < n; ++m) nd2[m] = r_rel[m].squaredNorm();
  for (std::size_t a = 0; a < n; ++a) {
    pd2[a * n + a] = 0.0;
    for (std::size_t b = a + 1; b < n; ++b) {
      const double d = (r_rel[b] - r_rel[a]).squaredNorm();
      pd2[a * n + b] = d;
      pd2[b * n + a] = d;
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    const Vec2& r_ji = r_rel[j];
    const double d_ij2 = nd2[j];
    const double* d_j = &pd2[j * n];  // |r_m - r_j|^2 = |r_mj|^2 by m
    wit.clear();
    wit_phi.clear();
    bool off = false;
    for (std::size_t m = 0; m < n && !off; ++m) {
      if (m == j) continue;
      if (!(nd2[m] < d_ij2)) continue;  // (5.15)
      if (!(d_j[m] < d_ij2)) continue;  // (5.16): r_mj = r_mi - r_ji
      const double f = phi(r_rel[m], r_ji);
      if (std::abs(f) < phi_d) {  // (5.18): the triangle (i, m, j) is flat
        off = true;
        break;
      }
      if (f != 0.0) {  // on the line (f = 0): in neither C_ij nor D_ij
        // (5.19)-(5.21): m in C_ij (f < 0) or D_ij (f > 0); a partner q on the other side with
        // |r_qm| < |r_ji| deactivates.
        const double* d_m = &pd2[m * n];
        for (std::size_t w = 0; w < wit.size() && !off; ++w) {
          const double g = wit_phi[w];
          if ((f < 0.0 && g > 0.0) || (f > 0.0 && g < 0.0))
            if (d_m[wit[w]] < d_ij2) off = true;  // (5.21): |r_nm| < |r_ji|
        }
        if (off) break;
      }
      wit.push_back(m);
      wit_phi.push_back(f);
    }
    sigma_out[j] = off ? 0 : 1;  // (5.22)
  }
}

// (5.26)
std::int32_t rank_update(const std::int32_t* sigma_ranks, std::size_t n, std::int32_t swarm_size) {
  std::int32_t best = swarm_size;  // min over the empty set: not connected
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t r = sigma_ranks[k];
    if (r >= 0 && r < best) best = r;
  }
  if (best >= swarm_size) return swarm_size;
  return std::min(best + 1, swarm_size);
}

// Algorithm 1, 0-based: advance m while the leader is past p_m along the next segment.
LeaderDirection leader_direction(const std::vector<Vec2>& path_o, const Vec2& r_o, std::size_t m) {
  LeaderDirection out;
  if (path_o.empty()) return out;
  if (m >= path_o.size()) m = path_o.size() - 1;
  while (m + 1 < path_o.size() && (path_o[m + 1] - path_o[m]).dot(r_o - path_o[m]) >= 0.0) ++m;
  out.m = m;
  const Vec2 d = path_o[m] - r_o;
  out.distance = d.norm();
  if (out.distance > 0.0 && std::isfinite(out.distance)) out.w = d / out.distance;
  return out;
}

void IndoorLocalGraph::build(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                             const IndoorParams& p, const PeerKept* peer) {
  const std::size_t cap = perception.agents.size();
  if (n_rel_.size() < cap) {
    n_rel_.resize(cap);
    n_dist_.resize(cap);
    n_rank_.resize(cap);
    n_id_.resize(cap);
    n_src_.resize(cap);
    sigma_.resize(cap);
    s_idx_.resize(cap);
    s_ranks_.resize(cap);
  }
  Vec2* rel = n_rel_.data();
  double* dist = n_dist_.data();
  std::int32_t* rank = n_rank_.data();
  core::AgentId* id = n_id_.data();
  std::uint32_t* src = n_src_.data();
  const double d_n2 = p.d_n * p.d_n;
  const std::int32_t* in_rank = ranks.data();
  const std::size_t n_ranks = ranks.size();
  std::size_t n = 0;
  for (std::size_t k = 0; k < cap; ++k) {
    const auto& a = perception.agents[k];
    if (!a.r_rel.allFinite()) continue;  // reject non-finite input
    const double d2 = a.r_rel.squaredNorm();
    if (!(d2 <= d_n2) || !(d2 > 0.0)) continue;  // (5.12): G_n keeps sensed agents within d_n
    rel[n] = a.r_rel;
    dist[n] = d2;  // |r_ji|^2 here; the distance itself only for the G_sigma neighbours below
    rank[n] = k < n_ranks ? in_rank[k] : kRankUnknown;
    id[n] = a.id;
    src[n] = static_cast<std::uint32_t>(k);
    ++n;
  }
  n_ = n;
  std::uint8_t* sigma = sigma_.data();
  if (n > 0) edge_activation(rel, n, p.phi_d, sigma);
  own_kept_.clear();
  const bool agree = p.sigma_agreement == SigmaAgreement::Either;
  for (std::size_t k = 0; k < n && agree; ++k)
    if (sigma[k]) own_kept_.push_back(id[k]);
  // sigma_ij = sigma_ji (5.13-5.14). The rules are symmetric only when every witness m of
  // (5.15)-(5.21) is seen by both ends; a wall can hide m from j. With Either the edge leaves
  // G_sigma only when j's own rules dropped it too (j's broadcast of k - 1 does not list i as kept),
  // so a witness that j cannot see never takes j's link away: in steady state the edge set is the
  // union of the two ends' own views, and sigma_ij = sigma_ji again.
  if (agree && peer)
    for (std::size_t k = 0; k < n; ++k)
      if (!sigma[k] && peer->kept(src[k])) sigma[k] = 1;
  s_ids_.clear();
  std::size_t ns = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!sigma[k]) continue;       // (5.14)
    dist[k] = std::sqrt(dist[k]);  // |r_ji| (the same sqrt of the same |r_ji|^2 as for every edge)
    s_idx_[ns] = k;
    s_ranks_[ns] = rank[k];
    ++ns;
    s_ids_.push_back(id[k]);
  }
  ns_ = ns;
}

IndoorFollower::IndoorFollower(const IndoorParams& params, std::size_t swarm_size)
    : p_(params), swarm_size_(static_cast<std::int32_t>(swarm_size)) {
  validate_indoor_params(p_);
  if (swarm_size < 2 || swarm_size > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
    throw std::invalid_argument("indoor follower: swarm_size = " + std::to_string(swarm_size) + " must be >= 2");
  rank_ = swarm_size_ - 1;  // (5.26) initial value
}

IndoorStep IndoorFollower::step(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                                const PeerKept* peer) {
  graph_.build(perception, ranks, p_, peer);
  IndoorStep out;
  Vec2 w = Vec2::Zero();

  // (5.32)-(5.33): repulsion from the closest visible obstacle point.
  if (perception.has_obstacle && perception.obstacle_rel.allFinite()) {
    const double z = perception.obstacle_rel.norm();
    if (z > 0.0) w += psi_obs(z, p_) * (perception.obstacle_rel / z);
  }

  // (5.35), (5.37), (5.39): collision, connectivity and compactness over N_i(G_sigma).
  const std::size_t ns = graph_.sigma_size();
  // A leaf of G_sigma (one neighbour) with LeafCompactness::Attract keeps only the attractive part
  // of (5.40): its one link is its last, and shorter links keep line of sight round corners.
  const bool leaf_attract_only = ns == 1 && p_.leaf_compactness == LeafCompactness::Attract;
  std::int32_t best = std::numeric_limits<std::int32_t>::max();
  for (std::size_t k = 0; k < ns; ++k) {
    const double z = graph_.sigma_dist(k);
    const double com = psi_com(z, p_);
    const double psi = psi_col_inline(z, p_) + psi_con(z, p_) + (leaf_attract_only ? std::max(0.0, com) : com);
    w += psi * (graph_.sigma_rel(k) / z);
    const std::int32_t r = graph_.sigma_rank(k);
    if (r >= 0 && r < best) best = r;
  }

  // (5.24)-(5.25): surrogate leaders are the G_sigma neighbours of lowest rank (nearest the leader
  // in hops), the virtual leader their centroid. (5.41)-(5.42): traction K_led |l_i - r_i| towards it.
  if (ns > 0 && best != std::numeric_limits<std::int32_t>::max()) {
    Vec2 l_rel = Vec2::Zero();
    int count = 0;
    for (std::size_t k = 0; k < ns; ++k) {
      if (graph_.sigma_rank(k) == best) {
        l_rel += graph_.sigma_rel(k);
        ++count;
      }
    }
    l_rel /= static_cast<double>(count);
    const double z = l_rel.norm();
    if (z > 0.0) w += psi_led(z, p_) * (l_rel / z);
    out.has_target = true;
    out.target_rel = l_rel;
  }

  // (5.30)
  out.u = saturate(w, p_.u_sat);
  // (5.26): the new estimate from the neighbours' previous ranks.
  rank_ = rank_update(graph_.s_ranks_.data(), graph_.ns_, swarm_size_);
  out.rank = rank_;
  return out;
}

IndoorLeader::IndoorLeader(const IndoorParams& params, std::size_t swarm_size, std::vector<Vec2> path_o)
    : p_(params), path_(std::move(path_o)) {
  validate_indoor_params(p_);
  if (swarm_size < 1) throw std::invalid_argument("indoor leader: swarm_size = 0 must be >= 1");
  if (path_.empty()) throw std::invalid_argument("indoor leader: path has no way-point");
  for (std::size_t k = 0; k < path_.size(); ++k) {
    if (!path_[k].allFinite())
      throw std::invalid_argument("indoor leader: way-point " + std::to_string(k) + " is not finite");
  }
}

IndoorStep IndoorLeader::step(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                              const Vec2& r_o, const PeerKept* peer) {
  graph_.build(perception, ranks, p_, peer);
  IndoorStep out;
  out.rank = 0;  // rho_N = 0 (5.23)
  if (!r_o.allFinite()) return out;

  // Algorithm 1: direction to the target way-point.
  const LeaderDirection dir = leader_direction(path_, r_o, m_);
  m_ = dir.m;
  out.has_target = true;
  out.target_rel = path_[m_] - r_o;

  // (5.43): u_lsat = alpha_lsat u_sat; u_lcon = max(0, alpha_lcon d_n - min_j |r_j - r_N|) over
  // N_N(G_sigma), 0 when the leader has no G_sigma neighbour (it waits for the swarm).
  const double u_lsat = p_.alpha_lsat * p_.u_sat;
  double d_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < graph_.sigma_size(); ++k) d_min = std::min(d_min, graph_.sigma_dist(k));
  const double u_lcon = std::max(0.0, p_.alpha_lcon * p_.d_n - d_min);
  double mag = std::min(u_lsat, u_lcon);
  // At the last way-point the leader stops on it instead of oscillating around it (Algorithm 1
  // leaves the end of the path open; see FIDELITY.md).
  if (m_ + 1 == path_.size()) mag = std::min(mag, dir.distance);
  out.u = dir.w * mag;  // (5.44)
  if (!out.u.allFinite()) out.u = Vec2::Zero();
  return out;
}

void IndoorLeader::resume(const Vec2& r_o, std::size_t from) {
  if (!r_o.allFinite()) return;
  if (path_.size() < 2) {
    m_ = 0;
    return;
  }
  from = std::min(from, path_.size() - 2);
  double best = std::numeric_limits<double>::infinity();
  std::size_t s_best = from;
  for (std::size_t s = from; s + 1 < path_.size(); ++s) {
    const Vec2 d = path_[s + 1] - path_[s];
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp((r_o - path_[s]).dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist2 = (path_[s] + t * d - r_o).squaredNorm();
    if (dist2 < best) {  // ties: the earlier segment
      best = dist2;
      s_best = s;
    }
  }
  m_ = s_best + 1;
}

bool better(const IndoorClaim& a, const IndoorClaim& b) {
  if (a.none()) return false;
  if (b.none()) return true;
  if (a.key != b.key) return a.key < b.key;
  if (a.id != b.id) return a.id < b.id;
  return a.hops < b.hops;
}

namespace {
std::uint64_t steps_of(double seconds, double Ts) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(seconds / Ts - 1e-9)));
}
}  // namespace

IndoorAgent::IndoorAgent(const IndoorParams& params, std::size_t swarm_size, core::AgentId id, bool leader,
                         std::vector<Vec2> path_o)
    : p_(params), N_(static_cast<std::int32_t>(swarm_size)), id_(id), follower_(params, swarm_size) {
  if (leader || p_.failover == Failover::Elect) {
    if (path_o.empty()) throw std::invalid_argument("indoor agent " + std::to_string(id) + ": no leader path");
    path_ = std::move(path_o);
  }
  if (leader) {
    leader_ = std::make_unique<IndoorLeader>(p_, swarm_size, path_);
    leading_ = true;
  }
  r_mem_ = N_;
  lost_steps_ = steps_of(p_.T_lost, p_.Ts);
  settle_steps_ = steps_of(p_.T_settle, p_.Ts);
  mem_steps_ = steps_of(p_.T_mem, p_.Ts);
  claim_ = initial_claim(p_, id_, leader);
}

IndoorClaim IndoorAgent::initial_claim(const IndoorParams& params, core::AgentId id, bool leader) {
  if (leader && params.failover == Failover::Elect) return {0, id, 0, 0};
  return IndoorClaim{};
}

IndoorStep IndoorAgent::step(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                             const std::vector<IndoorClaim>& claims, const Vec2& r_o, const PeerKept* peer) {
  took_lead_ = stepped_back_ = false;
  // The thesis' agent: the leader (Algorithm 1, 5.43-5.44) or a follower (5.30-5.42), (5.26).
  IndoorStep out = leading_ ? leader_->step(perception, ranks, r_o, peer) : follower_.step(perception, ranks, peer);
  if (p_.failover == Failover::Elect) elect(out, claims, r_o);
  ++k_;
  return out;
}

void IndoorAgent::elect(const IndoorStep& out, const std::vector<IndoorClaim>& claims, const Vec2& r_o) {
  // The best claim heard at k - 1, one hop further. Its own claim echoed back is skipped (it is
  // either still its own best, or it withdrew it and the echo must die out).
  IndoorClaim heard;
  for (const IndoorClaim& c : claims) {
    if (c.none() || c.id == id_ || c.hops + 1 >= N_) continue;
    IndoorClaim x = c;
    ++x.hops;
    if (better(x, heard)) heard = x;
  }
  if (!heard.none() && heard.key == 0 && heard.waypoint >= 0) last_waypoint_ = heard.waypoint;

  if (leading_) {
    if (!heard.none() && heard.key == 0 && heard.id < id_) {
      // Two leaders: the lower id leads; this one steps back and follows by rank from the next step.
      leading_ = false;
      stepped_back_ = true;
      lost_ = settle_ = 0;
      r_mem_ = N_;
      r_mem_k_ = k_;
      claim_ = heard;
      return;
    }
    claim_ = {0, id_, 0, static_cast<std::int32_t>(leader_->waypoint_index())};
    return;
  }

  // Rank memory and leader loss (5.26: rank N = no G_sigma path to a leader).
  const std::int32_t r = out.rank;
  if (r < N_) {
    if (r <= r_mem_ || k_ - r_mem_k_ >= mem_steps_) {
      r_mem_ = r;
      r_mem_k_ = k_;
    }
    lost_ = 0;
  } else {
    ++lost_;
  }
  IndoorClaim best = heard;
  const bool candidate = lost_ >= lost_steps_;
  if (candidate) {
    const IndoorClaim own{std::max<std::int32_t>(1, r_mem_), id_, 0, -1};
    if (better(own, best)) best = own;
  }
  settle_ = candidate && best.id == id_ ? settle_ + 1 : 0;
  claim_ = best;
  if (settle_ < settle_steps_) return;
  // Takes the lead: Algorithm 1 from its own position, from the segment its lost leader was on.
  if (!leader_) leader_ = std::make_unique<IndoorLeader>(p_, static_cast<std::size_t>(N_), path_);
  leader_->resume(r_o, last_waypoint_ > 0 ? static_cast<std::size_t>(last_waypoint_ - 1) : 0);
  leading_ = true;
  took_lead_ = true;
  lost_ = settle_ = 0;
  claim_ = {0, id_, 0, static_cast<std::int32_t>(leader_->waypoint_index())};
}

}  // namespace swarmnav::agent
