#pragma once
// The indoor swarming algorithm of thesis section 5.3: edge management on the local graphs
// G_n and G_sigma (5.11-5.22), the rank estimate (5.26) and virtual leader (5.24-5.25), the
// follower law (5.30-5.42) and the leader law (Algorithm 1, 5.43-5.44).
//
// Local information only. A step takes the agent's own perception (relative positions of the
// agents it senses, closest visible obstacle point), the ranks those agents broadcast at the
// previous tick, and for the leader its own position and the path. It returns the input u of
// (5.1) (metres per step, world frame x = north, y = east) and the new rank estimate; the set of
// G_sigma neighbours is kept for the recorder. No I/O, no clock, no randomness, no allocation once
// the scratch buffers have grown to the neighbourhood size.
#include "swarmnav/agent/indoor_params.hpp"
#include "swarmnav/core/messages.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace swarmnav::agent {

using Vec2 = Eigen::Vector2d;

/// Rank a neighbour is given when its broadcast is missing (no message this tick): it takes no part
/// in (5.25) or (5.26). Ranks are otherwise >= 0.
inline constexpr std::int32_t kRankUnknown = -1;

/// Throws std::invalid_argument naming the field and value when a Table 5.1 parameter is outside
/// the range its doc line gives, or a cross-field condition of chapter 5 fails
/// (d_c < d_n < d_s, d_o < l_o, d_c < l_c, l_n < d_n, u_sat <= u_max).
void validate_indoor_params(const IndoorParams& p);

// ---- Shaping functions psi of the five follower components. z is a distance in m; the value is a
// signed magnitude in m per step along the unit vector towards the obstacle / neighbour
// (negative = repulsive). ----

/// (5.34): -K_obs at z = d_o, 0 at z = l_o, hyperbolic in between with slope set by eps_obs;
/// 0 beyond l_o. Below d_o (already a failure of (5.3)) it is held at -K_obs, see FIDELITY.md.
double psi_obs(double z, const IndoorParams& p);
/// (5.36): -K_col at z = d_c, 0 at z = l_c; 0 beyond l_c, -K_col below d_c.
double psi_col(double z, const IndoorParams& p);
/// (5.38): 0 at z = l_n, +K_con (attractive) at z = d_n; 0 outside [l_n, d_n].
double psi_con(double z, const IndoorParams& p);
/// (5.40): linear, -K_com at z = d_c, 0 at z = d_c + alpha_com (d_n - d_c); 0 outside [d_c, d_n].
double psi_com(double z, const IndoorParams& p);
/// (5.42): K_led z.
double psi_led(double z, const IndoorParams& p);

/// (5.17): phi(p, q) = p^T H q / q^T q with H the +90 degree rotation; |phi(r_mi, r_ji)| is the
/// distance of m to the line (i, j) over |r_ji|, its sign the side of m. 0 when q = 0.
double phi(const Vec2& p, const Vec2& q);

/// (5.30): w scaled down to norm u_sat when longer; non-finite w gives 0.
Vec2 saturate(const Vec2& w, double u_sat);

/// sigma_ij of (5.22) for every G_n neighbour j of agent i. r_rel[k] = r_k - r_i for the n G_n
/// neighbours of i (all within d_n, all sensed); sigma_out[k] = 0 when (5.18) or (5.21) holds for
/// the edge (i, k), else 1. The witnesses m, n range over the same n neighbours (5.15-5.16, 5.19-5.20).
void edge_activation(const Vec2* r_rel, std::size_t n, double phi_d, std::uint8_t* sigma_out);

/// (5.26): min of the neighbours' ranks + 1 over the known (>= 0) ranks of the G_sigma neighbours,
/// capped at swarm_size (the value of "not connected to the leader"; also the value of an empty
/// neighbourhood).
std::int32_t rank_update(const std::int32_t* sigma_ranks, std::size_t n, std::int32_t swarm_size);

/// Algorithm 1 with 0-based way-point index m. Returns the unit direction to the target way-point
/// (zero when the leader sits on it) and the new target index.
struct LeaderDirection {
  Vec2 w = Vec2::Zero();  ///< unit direction to path[m], world frame
  std::size_t m = 0;      ///< index of the target way-point after the update
  double distance = 0.0;  ///< m, |path[m] - r_o|
};
LeaderDirection leader_direction(const std::vector<Vec2>& path_o, const Vec2& r_o, std::size_t m);

/// What one step returns.
struct IndoorStep {
  Vec2 u = Vec2::Zero();           ///< m per step, world frame, input of (5.1)
  std::int32_t rank = 0;           ///< new rank estimate (5.26), 0 for the leader
  bool has_target = false;         ///< a virtual leader (follower) or a way-point (leader) exists
  Vec2 target_rel = Vec2::Zero();  ///< m, virtual leader l_i - r_i (5.24) or way-point - r_N
};

/// What agent i heard from its sensed agents about the edges their own rules kept at the previous
/// tick (their broadcasts, IndoorParams::sigma_agreement). Asked only for the edges i's own rules
/// drop, so a caller can look broadcasts up lazily.
class PeerKept {
 public:
  virtual ~PeerKept() = default;
  /// Whether perception.agents[k]'s broadcast of the previous tick lists i among the edges its own
  /// rules kept (false when nothing was heard from it).
  virtual bool kept(std::size_t k) const = 0;
};

/// PeerKept from flags aligned with perception.agents (1 = kept me; missing entries count as 0).
class PeerKeptFlags final : public PeerKept {
 public:
  explicit PeerKeptFlags(const std::vector<std::uint8_t>& flags) : f_(flags) {}
  bool kept(std::size_t k) const override { return k < f_.size() && f_[k] != 0; }

 private:
  const std::vector<std::uint8_t>& f_;
};

/// Agent i's view of G_n and G_sigma built from one perception (5.11-5.14, 5.22). Reused buffers.
class IndoorLocalGraph {
 public:
  /// Keeps the sensed agents within d_n (5.12) with finite positions, computes sigma (5.22) and
  /// the G_sigma neighbours (5.14). `ranks` is aligned with perception.agents (missing entries
  /// count as kRankUnknown). With SigmaAgreement::Either an edge that i's own rules drop stays in
  /// G_sigma when `peer` says the other end's rules kept it (null: nothing heard); with Own `peer` is
  /// not read.
  void build(const core::Perception& perception, const std::vector<std::int32_t>& ranks, const IndoorParams& p,
             const PeerKept* peer = nullptr);

  std::size_t n_size() const { return n_; }       ///< |N_i(G_n)|
  std::size_t sigma_size() const { return ns_; }  ///< |N_i(G_sigma)|
  const Vec2& sigma_rel(std::size_t k) const { return n_rel_[s_idx_[k]]; }
  double sigma_dist(std::size_t k) const { return n_dist_[s_idx_[k]]; }
  std::int32_t sigma_rank(std::size_t k) const { return n_rank_[s_idx_[k]]; }
  core::AgentId sigma_id(std::size_t k) const { return n_id_[s_idx_[k]]; }
  const std::vector<core::AgentId>& sigma_ids() const { return s_ids_; }
  /// G_n neighbours whose edge this agent's own rules (5.18, 5.21, 5.22) keep (sigma = 1), ascending
  /// as in the perception: what the agent broadcasts for the sigma agreement (before the agreement).
  /// Empty with SigmaAgreement::Own (nothing to agree on).
  const std::vector<core::AgentId>& own_kept_ids() const { return own_kept_; }

 private:
  // The n_* arrays hold n_ entries, s_idx_ and s_ranks_ ns_; all keep the size of the longest
  // perception seen (written by index, no push_back bookkeeping per neighbour). n_dist_ holds the
  // distance |r_ji| for the G_sigma neighbours (the only ones read) and |r_ji|^2 for the others.
  std::size_t n_ = 0, ns_ = 0;
  std::vector<Vec2> n_rel_;
  std::vector<double> n_dist_;
  std::vector<std::int32_t> n_rank_;
  std::vector<core::AgentId> n_id_;
  std::vector<std::uint8_t> sigma_;
  std::vector<std::size_t> s_idx_;
  std::vector<core::AgentId> s_ids_;
  std::vector<std::int32_t> s_ranks_;
  std::vector<core::AgentId> own_kept_;
  std::vector<std::uint32_t> n_src_;  // index in perception.agents of each G_n neighbour
  friend class IndoorFollower;
  friend class IndoorLeader;
};

/// A follower i in V \ {N}: control law (5.30)-(5.42), rank estimate (5.26).
class IndoorFollower {
 public:
  /// swarm_size = N. Validates the parameters (throws std::invalid_argument). Initial rank N - 1 (5.26).
  IndoorFollower(const IndoorParams& params, std::size_t swarm_size);

  /// One tick. `ranks[k]` is the rank that perception.agents[k] broadcast at the previous tick,
  /// `peer` what they broadcast about the edges they kept (IndoorLocalGraph::build; null = nothing heard).
  IndoorStep step(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                  const PeerKept* peer = nullptr);

  std::int32_t rank() const { return rank_; }
  /// G_sigma neighbours of the last step (ids, ascending as in the perception).
  const std::vector<core::AgentId>& sigma_neighbours() const { return graph_.sigma_ids(); }
  /// Edges the agent's own rules kept at the last step (what it broadcasts, ascending).
  const std::vector<core::AgentId>& own_kept() const { return graph_.own_kept_ids(); }
  const IndoorParams& params() const { return p_; }

 private:
  IndoorParams p_;
  std::int32_t swarm_size_;
  std::int32_t rank_;
  IndoorLocalGraph graph_;
};

/// The leader N: Algorithm 1 and (5.43)-(5.44). Its rank is 0.
class IndoorLeader {
 public:
  /// path_o: way-points in the world frame (at least one, finite). Throws std::invalid_argument.
  IndoorLeader(const IndoorParams& params, std::size_t swarm_size, std::vector<Vec2> path_o);

  /// One tick from the leader's perception, its neighbours' previous ranks and its own position.
  IndoorStep step(const core::Perception& perception, const std::vector<std::int32_t>& ranks, const Vec2& r_o,
                  const PeerKept* peer = nullptr);

  std::int32_t rank() const { return 0; }
  std::size_t waypoint_index() const { return m_; }
  /// A successor's start on the path (failover): the target becomes the end of the path segment
  /// nearest r_o among the segments from `from` on (segment s joins way-points s and s + 1); the
  /// next step's Algorithm 1 goes on from there. Non-finite r_o leaves the target unchanged.
  void resume(const Vec2& r_o, std::size_t from);
  const std::vector<Vec2>& path() const { return path_; }
  const std::vector<core::AgentId>& sigma_neighbours() const { return graph_.sigma_ids(); }
  const std::vector<core::AgentId>& own_kept() const { return graph_.own_kept_ids(); }

 private:
  IndoorParams p_;
  std::vector<Vec2> path_;
  std::size_t m_ = 0;
  IndoorLocalGraph graph_;
};

/// A claim to the lead, broadcast to the sensed agents every tick with the rank (failover elect).
/// Claims are ordered by (key, id, hops); the lower wins. A leader claims key 0, a candidate its
/// remembered lowest rank (>= 1), so a live leader beats every candidate, and of two leaders the
/// lower id wins. Every agent relays the best claim it heard with hops + 1.
struct IndoorClaim {
  static constexpr std::int32_t kNone = -1;
  std::int32_t key = kNone;    ///< 0 a leader, >= 1 a candidate's remembered rank, kNone no claim
  core::AgentId id = 0;        ///< the claimant
  std::int32_t hops = 0;       ///< hops from the claimant, [0, N)
  std::int32_t waypoint = -1;  ///< a leader's target way-point index (-1: none known)
  bool none() const { return key < 0; }
};
/// a before b in the order above (a claim before no claim).
bool better(const IndoorClaim& a, const IndoorClaim& b);

/// One indoor agent with leader failover (IndoorParams::failover, swarmnav's extension; the thesis
/// has a fixed leader N and aborts without it, 6.2): an IndoorFollower or IndoorLeader stepped as
/// the thesis does, plus, with Failover::Elect, a local election after each step:
/// - lost: its rank (5.26) has been at the cap N (no G_sigma path to a leader) for T_lost;
/// - candidate: a lost agent claims the lead with key (r_mem, id), r_mem the lowest rank it held in
///   the T_mem before it lost its leader (1 for the former neighbours of the leader, the front);
/// - flood: every agent relays the best claim heard from its sensed agents at the previous tick
///   (hops + 1, dropped at hops >= N, so a claim whose source is gone dies out within N ticks);
/// - takes the lead: a candidate whose own claim was the best it heard for T_settle becomes a leader
///   and follows Algorithm 1 from its own position, from the path segment of the way-point its lost
///   leader last claimed (IndoorLeader::resume);
/// - two leaders: a leader that hears a leader's claim (key 0) of a lower id steps back to follower.
/// With None, or while its leader is reachable, the agent computes what the thesis' agent computes
/// (the same IndoorFollower / IndoorLeader calls, bit for bit); the claims only add to the broadcast.
class IndoorAgent {
 public:
  /// path_o: the leader path (held by every agent with Failover::Elect, by the leader otherwise;
  /// may be empty for a follower with Failover::None). Throws std::invalid_argument (parameters,
  /// swarm_size < 2, a leader or an Elect agent without a path).
  IndoorAgent(const IndoorParams& params, std::size_t swarm_size, core::AgentId id, bool leader,
              std::vector<Vec2> path_o);

  /// The claim agent `id` broadcasts before its first step: the initial leader's {0, id, 0, 0} with
  /// Failover::Elect, else none. Common knowledge of the protocol, as the initial ranks are (5.26).
  static IndoorClaim initial_claim(const IndoorParams& params, core::AgentId id, bool leader);

  /// One tick: ranks[k] and claims[k] are what perception.agents[k] broadcast at the previous tick
  /// (missing: kRankUnknown, a none claim); r_o the agent's own position, read only while it leads
  /// or when it takes the lead.
  IndoorStep step(const core::Perception& perception, const std::vector<std::int32_t>& ranks,
                  const std::vector<IndoorClaim>& claims, const Vec2& r_o, const PeerKept* peer = nullptr);

  core::AgentId id() const { return id_; }
  bool leading() const { return leading_; }
  std::int32_t rank() const { return leading_ ? 0 : follower_.rank(); }
  /// What it broadcasts for the next tick (none with Failover::None).
  const IndoorClaim& claim() const { return claim_; }
  /// What the last step changed: took the lead (from then on leading()), stepped back.
  bool took_lead() const { return took_lead_; }
  bool stepped_back() const { return stepped_back_; }
  /// The leader's target way-point index (0 while not leading).
  std::size_t waypoint_index() const { return leader_ ? leader_->waypoint_index() : 0; }
  const std::vector<core::AgentId>& sigma_neighbours() const {
    return leading_ ? leader_->sigma_neighbours() : follower_.sigma_neighbours();
  }
  const std::vector<core::AgentId>& own_kept() const { return leading_ ? leader_->own_kept() : follower_.own_kept(); }

 private:
  void elect(const IndoorStep& out, const std::vector<IndoorClaim>& claims, const Vec2& r_o);

  IndoorParams p_;
  std::int32_t N_;
  core::AgentId id_;
  std::vector<Vec2> path_;
  IndoorFollower follower_;
  std::unique_ptr<IndoorLeader> leader_;
  bool leading_ = false;
  IndoorClaim claim_;
  bool took_lead_ = false, stepped_back_ = false;
  std::uint64_t k_ = 0;                  // steps done
  std::int32_t r_mem_ = 0;               // lowest rank remembered (T_mem)
  std::uint64_t r_mem_k_ = 0;            // step at which r_mem_ was set
  std::uint64_t lost_ = 0, settle_ = 0;  // steps at the cap, steps with its own claim the best
  std::int32_t last_waypoint_ = -1;      // the last leader claim's way-point heard
  std::uint64_t lost_steps_ = 1, settle_steps_ = 1, mem_steps_ = 1;
};

}  // namespace swarmnav::agent
