#pragma once
// Parameters of the injected channel model (docs/TRANSPORT.md section 1; thesis 4.2 for tau_com).
namespace swarmnav::core {

struct ChannelParams {
  double tau_com = 0.2;       ///< s, one-hop delay, >= 0; 0.2 s measured in thesis 4.5.3 (bound 3*Ts, 4.2)
  double jitter = 0.0;        ///< s, std-dev of a Gaussian added to each delivery delay (clamped >= 0), >= 0
  double d_com = 100.0;       ///< m, one-hop communication range, > 0; large enough that the 8-agent test is one hop
  double loss = 0.0;          ///< probability a message is lost, [0, 1] (1 = nothing arrives)
  double burst_length = 1.0;  ///< mean run of consecutive losses in messages (Gilbert chain, channel.hpp LinkLoss), >=
                              ///< max(1, loss/(1-loss)); 1 = independent losses
};

}  // namespace swarmnav::core
