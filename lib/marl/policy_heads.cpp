#include "marl/policy_heads.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marl::team {

double masked_softmax(std::span<const float> logits, std::span<const std::uint8_t> mask,
                      std::span<double> p) {
  double top = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (std::size_t a = 0; a < logits.size(); ++a) {
    if (!mask[a]) continue;
    if (!std::isfinite(logits[a])) throw NonFiniteLogits();
    top = std::max(top, static_cast<double>(logits[a]));
    any = true;
  }
  if (!any) throw std::logic_error("a policy head has no valid action");
  double sum = 0;
  for (std::size_t a = 0; a < logits.size(); ++a) {
    p[a] = mask[a] ? std::exp(static_cast<double>(logits[a]) - top) : 0.0;
    sum += p[a];
  }
  for (std::size_t a = 0; a < logits.size(); ++a) p[a] /= sum;
  return top + std::log(sum);
}

int sample_head(std::span<const float> logits, std::span<const std::uint8_t> mask,
                std::span<double> scratch, Rng& rng) {
  masked_softmax(logits, mask, scratch);
  const int a = rng.categorical(scratch.first(logits.size()));
  // The categorical draw's last index absorbs rounding; never return a masked action.
  if (!mask[static_cast<std::size_t>(a)]) {
    for (std::size_t b = logits.size(); b-- > 0;) {
      if (mask[b]) return static_cast<int>(b);
    }
  }
  return a;
}

double head_log_prob(std::span<const float> logits, std::span<const std::uint8_t> mask, int action,
                     std::span<double> scratch) {
  const double lse = masked_softmax(logits, mask, scratch);
  return static_cast<double>(logits[static_cast<std::size_t>(action)]) - lse;
}

double surrogate_gradient(double logp_new, double logp_old, double advantage, double clip,
                          double& loss, bool& clipped) {
  clipped = false;
  if (clip <= 0) {
    loss = -advantage * logp_new;
    return -advantage;
  }
  const double r = std::exp(logp_new - logp_old);
  const double r_clipped = std::clamp(r, 1 - clip, 1 + clip);
  // min(r A, clip(r) A): the clipped term wins (and carries no gradient) exactly when r is
  // outside the band on the side the advantage pushes towards.
  if (r * advantage <= r_clipped * advantage) {
    loss = -r * advantage;
    return -advantage * r;
  }
  loss = -r_clipped * advantage;
  clipped = true;
  return 0.0;
}

double add_head_gradient(std::span<const float> logits, std::span<const std::uint8_t> mask,
                         int action, double dloss_dlogp, double entropy_coef, double weight,
                         std::span<float> grad, std::span<double> p) {
  masked_softmax(logits, mask, p);
  double entropy = 0;
  for (std::size_t a = 0; a < logits.size(); ++a) {
    if (p[a] > 0) entropy -= p[a] * std::log(p[a]);
  }
  for (std::size_t a = 0; a < logits.size(); ++a) {
    if (!mask[a]) continue;
    // dlogp(action)/dz_a = [a == action] - p_a;  dH/dz_a = -p_a (log p_a + H).
    const double dlogp = (static_cast<int>(a) == action ? 1.0 : 0.0) - p[a];
    const double dentropy = p[a] > 0 ? -p[a] * (std::log(p[a]) + entropy) : 0.0;
    grad[a] += static_cast<float>(weight * (dloss_dlogp * dlogp - entropy_coef * dentropy));
  }
  return entropy;
}

}  // namespace marl::team
