#include "swarmnav/scenario/sample_limits.hpp"

#include "swarmnav/scenario/configs.hpp"

#include <algorithm>
#include <cmath>

namespace swarmnav::scenario {

namespace {
// The largest deviation the own-state estimate adds per axis (sim/estimate_noise.hpp): bias,
// 10 sigma (never reached by a Gaussian draw) and the scale error on a value of magnitude `of`.
double noise_allowance(const sim::AxisNoise& n, double of) {
  return n.bias.cwiseAbs().maxCoeff() + 10.0 * n.sigma.maxCoeff() + n.scale.cwiseAbs().maxCoeff() * of;
}
}  // namespace

transport::SampleLimits sample_limits(const Scenario& s) {
  transport::SampleLimits l;
  l.agents = s.ids();
  l.swarm_id = s.swarm_id;
  const double Ts = s.Ts();
  l.Ts = Ts;
  // The world's extent: homes, waypoints, the origin (indoor entries carry r_o = 0) and indoors the map.
  core::Vec3 lo = core::Vec3::Zero(), hi = core::Vec3::Zero();
  auto add = [&](const core::Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& a : s.agents) add(a.home_o);
  for (const auto& w : s.waypoints) add(w);
  if (s.mode == Mode::Indoor) {
    const sim::Box b = scenario_map(s).bounds();
    add(core::Vec3(b.min.x(), b.min.y(), 0.0));
    add(core::Vec3(b.max.x(), b.max.y(), 0.0));
    if (s.random_init.area) {
      const auto& a = *s.random_init.area;
      add(core::Vec3(a[0], a[1], 0.0));
      add(core::Vec3(a[2], a[3], 0.0));
    }
  }
  double margin = kPositionMargin;
  if (s.mode == Mode::Outdoor) {
    const double extent = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) + kPositionMargin;
    margin += noise_allowance(s.noise.position, extent);
  }
  l.box_min = lo - core::Vec3::Constant(margin);
  l.box_max = hi + core::Vec3::Constant(margin);
  l.rel_max = (l.box_max - l.box_min).norm();  // two points of the world
  if (s.mode == Mode::Outdoor) {
    // No outdoor parameter bounds the speed: kOutdoorSpeed, and no faster than u_sat for the whole run.
    const double v = kBoundFactor * std::min(kOutdoorSpeed, s.outdoor.u_sat * s.duration);
    l.v_max = v + noise_allowance(s.noise.velocity, v);
    l.u_max = kBoundFactor * s.outdoor.u_sat;  // the controllers saturate each component at u_sat (3.26)
    // T_msg: the swarm map's expiry (4.3.1); an older entry is useless and a forged one would not expire.
    l.max_age = s.outdoor.T_msg;
  } else {
    l.u_max = kBoundFactor * s.indoor.u_max;  // m per step (5.1)
    l.v_max = kBoundFactor * s.indoor.u_max / Ts;
    l.max_age = 1.0;  // s: indoors only the previous tick's entry is used (5.26); 1 s is 100 ticks at Ts = 0.01
  }
  l.last_tick = static_cast<std::uint64_t>(std::ceil(s.duration / Ts)) + 1;
  // Ticks and seqs within one expiry of the receiver's own (at least 2: a peer one tick ahead).
  l.window = std::max<std::uint64_t>(2, static_cast<std::uint64_t>(std::ceil(l.max_age / Ts)));
  return l;
}

}  // namespace swarmnav::scenario
