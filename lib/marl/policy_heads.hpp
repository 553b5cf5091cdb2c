#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>

#include "core/rng.hpp"

namespace marl::team {

// The per-agent softmax heads of a factorized policy (report Figure 18): agent i's actions get
// |A_i| logits of their own, the joint policy is the product of the heads, so n agents need
// sum_i |A_i| outputs instead of prod_i |A_i|. Masked actions have probability 0 (their logits
// are never read). These functions are the whole policy-gradient loss, so they are what the
// gradient checks test.

/// A valid action's logit is not finite: the actor diverged (its parameters may still be
/// finite, as after a step at a learning rate of 1e12). The learner reports it as a Divergence.
struct NonFiniteLogits : std::runtime_error {
  NonFiniteLogits() : std::runtime_error("a valid action's logit is not finite") {}
};

/// The masked softmax of one head into `probabilities` (same width); returns log-sum-exp.
/// Throws NonFiniteLogits for a non-finite valid logit, std::logic_error when no action is valid.
double masked_softmax(std::span<const float> logits, std::span<const std::uint8_t> mask,
                      std::span<double> probabilities);
/// A draw from the head's distribution.
int sample_head(std::span<const float> logits, std::span<const std::uint8_t> mask,
                std::span<double> scratch, Rng& rng);
/// log pi(action) of the head.
double head_log_prob(std::span<const float> logits, std::span<const std::uint8_t> mask, int action,
                     std::span<double> scratch);

/// The clipped surrogate of PPO (Schulman et al. 2017) for one ratio group (the heads whose
/// log-probabilities add up to the group's: every agent of a time step for a centralized
/// factorized policy, one agent for a decentralized one): L = -min(r A, clip(r, 1 - eps,
/// 1 + eps) A) with r = exp(logp_new - logp_old); clip 0 is the plain advantage actor-critic,
/// L = -A logp_new. Returns dL/dlogp_new; `clipped` is set when the gradient was cut.
double surrogate_gradient(double logp_new, double logp_old, double advantage, double clip,
                          double& loss, bool& clipped);

/// Adds to `grad` (the head's logits) d/dz of  g * logp(action) - entropy_coef * H(pi), scaled
/// by `weight`, where g is the surrogate's dL/dlogp; returns the head's entropy H.
double add_head_gradient(std::span<const float> logits, std::span<const std::uint8_t> mask,
                         int action, double dloss_dlogp, double entropy_coef, double weight,
                         std::span<float> grad, std::span<double> scratch);

}  // namespace marl::team
