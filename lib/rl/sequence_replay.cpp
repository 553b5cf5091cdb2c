#include "rl/sequence_replay.hpp"

#include <algorithm>
#include <stdexcept>

#include "rl/learner_parts.hpp"

namespace marl::rl {

SequenceReplay::SequenceReplay(std::size_t capacity, int copies, int observation_size,
                               int mask_size, int actions, int rewards)
    : per_ring_(capacity / static_cast<std::size_t>(std::max(copies, 1))),
      d_(static_cast<std::size_t>(observation_size)),
      mask_size_(static_cast<std::size_t>(mask_size)),
      actions_(static_cast<std::size_t>(actions)),
      rewards_(static_cast<std::size_t>(rewards)) {
  if (copies < 1 || per_ring_ == 0) {
    throw std::invalid_argument("a sequence replay needs at least one step per copy");
  }
  rings_.resize(static_cast<std::size_t>(copies));
  for (Ring& ring : rings_) {
    ring.observations.assign(per_ring_ * d_, 0.0f);
    ring.next_observations.assign(per_ring_ * d_, 0.0f);
    ring.rewards.assign(per_ring_ * rewards_, 0.0f);
    ring.actions.assign(per_ring_ * actions_, 0);
    ring.episode_steps.assign(per_ring_, 0);
    ring.terminated.assign(per_ring_, 0);
    ring.ended.assign(per_ring_, 0);
    ring.next_masks.assign(per_ring_ * mask_size_, 0);
  }
}

double SequenceReplay::bytes(std::size_t capacity, int observation_size, int mask_size, int actions,
                             int rewards) {
  const double per = 2.0 * observation_size * sizeof(float) + rewards * sizeof(float) +
                     (actions + 1.0) * sizeof(int) + 2 + static_cast<double>(mask_size);
  return static_cast<double>(capacity) * per;
}

std::size_t SequenceReplay::size() const {
  std::size_t n = 0;
  for (const Ring& ring : rings_) n += ring.size;
  return n;
}

void SequenceReplay::add(int copy, std::span<const float> observation, std::span<const int> actions,
                         std::span<const float> rewards, std::span<const float> next_observation,
                         bool terminated, bool ended, std::span<const std::uint8_t> next_mask) {
  Ring& ring = rings_.at(static_cast<std::size_t>(copy));
  const std::size_t s = ring.next;
  std::copy(observation.begin(), observation.end(), ring.observations.begin() + s * d_);
  std::copy(next_observation.begin(), next_observation.end(),
            ring.next_observations.begin() + s * d_);
  std::copy_n(rewards.begin(), rewards_,
              ring.rewards.begin() + static_cast<std::ptrdiff_t>(s * rewards_));
  std::copy_n(actions.begin(), actions_,
              ring.actions.begin() + static_cast<std::ptrdiff_t>(s * actions_));
  ring.episode_steps[s] = ring.episode_step;
  ring.terminated[s] = terminated ? 1 : 0;
  ring.ended[s] = ended ? 1 : 0;
  if (mask_size_ > 0)
    std::copy(next_mask.begin(), next_mask.end(), ring.next_masks.begin() + s * mask_size_);
  ring.episode_step = ended ? 0 : ring.episode_step + 1;
  ring.next = (ring.next + 1) % per_ring_;
  ring.size = std::min(ring.size + 1, per_ring_);
}

void SequenceReplay::sample(int sequences, const SequenceDef& def, Rng& rng,
                            SequenceBatch& out) const {
  const std::size_t total = size();
  if (total == 0) throw std::logic_error("sampling an empty sequence replay");
  const int B = sequences, L = def.length, burn_in = def.burn_in;
  const auto d = static_cast<Eigen::Index>(d_);
  out.sequences = B;
  out.length = L;
  out.burn_in = burn_in;
  out.mask_size = mask_size_;
  out.action_size = actions_;
  out.reward_size = rewards_;
  out.burn.setZero(d, static_cast<Eigen::Index>(burn_in) * B);
  out.burn_resets.assign(static_cast<std::size_t>(burn_in * B), 0);
  out.inputs.setZero(d, static_cast<Eigen::Index>(L + 1) * B);
  out.input_resets.assign(static_cast<std::size_t>((L + 1) * B), 0);
  const auto steps = static_cast<std::size_t>(L * B);
  out.actions.assign(steps * actions_, 0);
  out.rewards.assign(steps * rewards_, 0.0f);
  out.valid.assign(steps, 0);
  out.terminated.assign(steps, 0);
  out.next_masks.assign(steps * mask_size_, 1);
  auto put = [&](nn::Matrix<float>& m, std::size_t column, const std::vector<float>& from,
                 std::size_t at) {
    std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(at * d_), d_,
                m.col(static_cast<Eigen::Index>(column)).data());
  };
  for (int b = 0; b < B; ++b) {
    std::size_t u = rng.below(total);
    std::size_t r = 0;
    while (u >= rings_[r].size) u -= rings_[r++].size;
    const Ring& ring = rings_[r];
    // The drawn step's chunk starts at a multiple of the length from its episode's start; an
    // overwritten start clips it to the oldest step kept, of the same episode.
    const auto k = static_cast<std::size_t>(ring.episode_steps[slot(ring, u)] % L);
    const std::size_t start = u >= k ? u - k : 0;
    const std::size_t burn = std::min<std::size_t>(
        {static_cast<std::size_t>(burn_in),
         static_cast<std::size_t>(ring.episode_steps[slot(ring, start)]), start});
    for (std::size_t j = 0; j < burn; ++j) {
      put(out.burn, (burn_in - burn + j) * B + b, ring.observations, slot(ring, start - burn + j));
    }
    if (burn > 0) {
      out.burn_resets[(burn_in - burn) * B + b] = 1;
    } else {
      out.input_resets[static_cast<std::size_t>(b)] = 1;
    }
    // A clipped chunk still ends where its chunk does, so chunks never overlap.
    const int end = L - ring.episode_steps[slot(ring, start)] % L;
    int len = 0;
    std::size_t last = 0;
    while (len < end && start + static_cast<std::size_t>(len) < ring.size) {
      last = slot(ring, start + static_cast<std::size_t>(len));
      const std::size_t at = out.index(len, b);
      put(out.inputs, at, ring.observations, last);
      std::copy_n(ring.actions.begin() + static_cast<std::ptrdiff_t>(last * actions_), actions_,
                  out.actions.begin() + static_cast<std::ptrdiff_t>(at * actions_));
      std::copy_n(ring.rewards.begin() + static_cast<std::ptrdiff_t>(last * rewards_), rewards_,
                  out.rewards.begin() + static_cast<std::ptrdiff_t>(at * rewards_));
      out.valid[at] = 1;
      out.terminated[at] = ring.terminated[last];
      std::copy_n(ring.next_masks.begin() + static_cast<std::ptrdiff_t>(last * mask_size_),
                  mask_size_,
                  out.next_masks.begin() + static_cast<std::ptrdiff_t>(at * mask_size_));
      ++len;
      if (ring.ended[last]) break;
    }
    put(out.inputs, out.index(len, b), ring.next_observations, last);
  }
}

SequenceTargets::SequenceTargets(double gamma) : discounts_(discount_powers(gamma)) {}

void SequenceTargets::count(const SequenceBatch& b) {
  const auto B = static_cast<std::size_t>(b.sequences);
  lengths_.assign(B, 0);
  for (std::size_t i = 0; i < b.valid.size(); ++i) lengths_[i % B] += b.valid[i];
}

void SequenceTargets::returns(const SequenceBatch& b, std::span<const double> rewards,
                              std::span<const double> bootstrap, int n_step, double lambda,
                              float* y) const {
  for (int s = 0; s < b.sequences; ++s) {
    const int len = lengths_[static_cast<std::size_t>(s)];
    double g_next = 0;  // lambda: G_{t+1}
    for (int t = len; t-- > 0;) {
      const std::size_t i = b.index(t, s);
      double g = 0;
      if (lambda > 0) {
        const double v = b.terminated[i] ? 0.0 : bootstrap[i];
        const double ahead = t + 1 == len ? v : (1 - lambda) * v + lambda * g_next;
        g = rewards[i] + (b.terminated[i] ? 0.0 : discounts_[1] * ahead);
        g_next = g;
      } else {
        // Termination can only be a chunk's last step, so it ends the sum where m reaches it.
        const int m = std::min(n_step, len - t);
        for (int k = 0; k < m; ++k) {
          g += discounts_[static_cast<std::size_t>(k)] * rewards[b.index(t + k, s)];
        }
        const std::size_t last = b.index(t + m - 1, s);
        if (!b.terminated[last]) g += discounts_[static_cast<std::size_t>(m)] * bootstrap[last];
      }
      y[i] = static_cast<float>(g);
    }
  }
}

SequenceTargets::Sums SequenceTargets::compute(const SequenceBatch& b, nn::ConstRef<float> online_q,
                                               nn::ConstRef<float> target_q, int n_step,
                                               bool double_q, nn::Matrix<float>& y,
                                               std::vector<float>& weights, double lambda) {
  const int B = b.sequences, L = b.length;
  const auto steps = static_cast<std::size_t>(L * B);
  const Eigen::Index actions = online_q.rows();
  count(b);
  Sums sums;
  for (const int len : lengths_) sums.valid += len;
  y.resize(1, static_cast<Eigen::Index>(steps));
  weights.assign(steps, 0.0f);
  const auto& chooser = double_q ? online_q : target_q;
  // V(s) after each real step that did not terminate: Q_target at a*, among the actions valid
  // there.
  rewards_.assign(steps, 0.0);
  bootstrap_.assign(steps, 0.0);
  for (std::size_t i = 0; i < steps; ++i) {
    if (!b.valid[i]) continue;
    rewards_[i] = b.rewards[i];
    if (b.terminated[i]) continue;
    const auto next = static_cast<Eigen::Index>(i) + B;
    const std::uint8_t* mask = b.mask_size > 0 ? b.next_masks.data() + i * b.mask_size : nullptr;
    Eigen::Index best = -1;
    for (Eigen::Index a = 0; a < actions; ++a) {
      if ((mask == nullptr || mask[a]) && (best < 0 || chooser(a, next) > chooser(best, next))) {
        best = a;
      }
    }
    if (best < 0) throw std::logic_error("no valid action after a replayed step");
    bootstrap_[i] = target_q(best, next);
  }
  returns(b, rewards_, bootstrap_, n_step, lambda, y.data());
  for (int s = 0; s < B; ++s) {
    for (int t = 0; t < L; ++t) {
      const std::size_t i = b.index(t, s);
      const auto col = static_cast<Eigen::Index>(i);
      const double qa = online_q(b.actions[i], col);
      if (!b.valid[i]) {
        y(0, col) = static_cast<float>(qa);  // padding: no error, no gradient
        continue;
      }
      weights[i] = static_cast<float>(steps) / static_cast<float>(sums.valid);
      sums.abs_td += std::abs(static_cast<double>(y(0, col)) - qa);
      sums.q += qa;
    }
  }
  return sums;
}

void SequenceReplay::save(StateWriter& w) const {
  for (const Ring& ring : rings_) {
    w.put(static_cast<std::uint64_t>(ring.next));
    w.put(static_cast<std::uint64_t>(ring.size));
    w.put(ring.episode_step);
    w.put_vector(ring.observations);
    w.put_vector(ring.next_observations);
    w.put_vector(ring.rewards);
    w.put_vector(ring.actions);
    w.put_vector(ring.episode_steps);
    w.put_vector(ring.terminated);
    w.put_vector(ring.ended);
    w.put_vector(ring.next_masks);
  }
}

void SequenceReplay::load(StateReader& r, int actions) {
  for (Ring& ring : rings_) {
    const auto next = r.get<std::uint64_t>();
    const auto size = r.get<std::uint64_t>();
    if (size > per_ring_ || next >= per_ring_ || (size < per_ring_ && next != size)) {
      r.fail("holds a sequence replay past its end");
    }
    ring.next = next;
    ring.size = size;
    ring.episode_step = r.get_in<int>(0, 2000000000, "episode step");
    r.get_array(std::span<float>(ring.observations));
    r.get_array(std::span<float>(ring.next_observations));
    r.get_array(std::span<float>(ring.rewards));
    r.get_array(std::span<int>(ring.actions));
    r.get_array(std::span<int>(ring.episode_steps));
    r.get_array(std::span<std::uint8_t>(ring.terminated));
    r.get_array(std::span<std::uint8_t>(ring.ended));
    r.get_array(std::span<std::uint8_t>(ring.next_masks));
    for (const int a : ring.actions) {
      if (a < 0 || a >= actions) r.fail("holds an action outside this run's actions");
    }
    for (const int t : ring.episode_steps) {
      if (t < 0) r.fail("holds a negative episode step");
    }
    for (std::size_t i = 0; i < per_ring_; ++i) {
      if (ring.terminated[i] > 1 || ring.ended[i] > 1 || ring.terminated[i] > ring.ended[i]) {
        r.fail("holds invalid episode flags");
      }
    }
  }
}

}  // namespace marl::rl
