#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/rng.hpp"
#include "nn/tensor.hpp"

namespace marl::rl {

/// How a recurrent learner cuts its episodes for training: chunks of `length` steps from each
/// episode's start (an episode no longer than the length is trained whole, as PyMARL trains its
/// recurrent agents), each preceded by up to `burn_in` earlier steps of its episode that only
/// rebuild the recurrent state (R2D2's burn-in, Kapturowski et al. 2019): the state starts at
/// zero at the earliest of them, which is exact where they reach back to the episode's start.
struct SequenceDef {
  int length = 16;
  int burn_in = 0;
};

/// A minibatch of sequences laid out step-major, as nn::Network::forward_sequences takes them:
/// column t * sequences + b is step t of sequence b.
struct SequenceBatch {
  int sequences = 0, length = 0, burn_in = 0;
  /// The burn-in steps' observations (burn_in x sequences columns), right-aligned: a sequence
  /// with fewer earlier steps is padded at the front, and `burn_resets` marks its first real
  /// step, from which the state starts at zero.
  nn::Matrix<float> burn;
  std::vector<std::uint8_t> burn_resets;
  /// The trained steps' observations, then the observation after the last of them: (length + 1)
  /// x sequences columns; a sequence that ends early is padded after its bootstrap column.
  /// `input_resets` marks the first step of a sequence without burn-in.
  nn::Matrix<float> inputs;
  std::vector<std::uint8_t> input_resets;
  /// Per trained step (length x sequences, step-major): the taken actions (action_size each)
  /// and rewards (reward_size each: a team's agents have one each), whether the step is real
  /// (1) or padding (0), whether it terminated the episode.
  std::vector<int> actions;
  std::vector<float> rewards;
  std::size_t action_size = 1, reward_size = 1;
  std::vector<std::uint8_t> valid, terminated;
  /// The actions valid after each trained step (mask_size per step), where the memory keeps them.
  std::vector<std::uint8_t> next_masks;
  std::size_t mask_size = 0;

  std::size_t index(int step, int sequence) const {
    return static_cast<std::size_t>(step) * static_cast<std::size_t>(sequences) +
           static_cast<std::size_t>(sequence);
  }
};

/// The TD targets of a SequenceBatch's trained steps: for step t of a sequence,
///   y_t = sum_{k < m} gamma^k r_{t+k} + gamma^m Q_target(s_{t+m}, a*),  m = min(n_step, steps
/// left in the sequence), without the bootstrap where the m-th step terminated its episode; a* is
/// the target's argmax over the actions valid in s_{t+m}, or the online network's (double DQN).
/// Both networks' Q come from a forward of the batch's inputs (actions x (length + 1) *
/// sequences), carried along the sequence, so s_{t+m} is the state the sequence's own memory
/// reaches there. A chunk that ends before n_step more steps takes the shorter return (the usual
/// truncation); the rewards are the behaviour policy's, uncorrected, as in dqn's n-step returns.
/// With lambda > 0 the target is the lambda-return instead, from the chunk's end backwards:
///   G_t = r_t + gamma ((1 - lambda) V(s_{t+1}) + lambda G_{t+1}),  V(s) = Q_target(s, a*),
/// bootstrapped from V alone at the chunk's last step and ending at a termination (TD(lambda)'s
/// targets, uncorrected: PyMARL's td_lambda; lambda 1 is the chunk's whole return).
class SequenceTargets {
 public:
  explicit SequenceTargets(double gamma);
  struct Sums {
    int valid = 0;      ///< real steps
    double abs_td = 0;  ///< sum of |y - Q(s, a)| over them
    double q = 0;       ///< sum of Q(s, a)
  };
  /// Writes y (1 x length * sequences) and the loss weights: 0 for padding (whose y is the
  /// online Q itself), else length * sequences / valid, so the loss is the mean over real steps.
  Sums compute(const SequenceBatch& b, nn::ConstRef<float> online_q, nn::ConstRef<float> target_q,
               int n_step, bool double_q, nn::Matrix<float>& y, std::vector<float>& weights,
               double lambda = 0);

  /// The same targets from values already worked out: after count(b), y[i] for every real step
  /// i (b.index's order) from its reward `rewards[i]` and `bootstrap[i]`, the value of the state
  /// after it (read where the step did not terminate); padding is left as it is. (A team's
  /// learner calls it once per trained value, with the mixer's bootstrap.)
  void count(const SequenceBatch& b);
  void returns(const SequenceBatch& b, std::span<const double> rewards,
               std::span<const double> bootstrap, int n_step, double lambda, float* y) const;
  /// The real steps of sequence s (after count()).
  int length(int s) const { return lengths_[static_cast<std::size_t>(s)]; }

 private:
  std::vector<double> discounts_;            ///< [k]: gamma^k
  std::vector<int> lengths_;                 ///< real steps of each sequence
  std::vector<double> rewards_, bootstrap_;  ///< compute()'s per step
};

/// The replay memory of a recurrent learner: each collection copy's steps in order in its own
/// FIFO ring of capacity / copies steps, so an episode's steps lie one after another; sampling
/// draws steps uniformly over all rings and trains the chunk (SequenceDef) each belongs to.
class SequenceReplay {
 public:
  /// Steps of `observation_size` numbers, `actions` actions and `rewards` rewards each (a
  /// team's: one per agent), with `mask_size` flags of the actions valid after them (0: none).
  SequenceReplay(std::size_t capacity, int copies, int observation_size, int mask_size,
                 int actions = 1, int rewards = 1);
  /// The bytes such a memory allocates.
  static double bytes(std::size_t capacity, int observation_size, int mask_size, int actions = 1,
                      int rewards = 1);

  std::size_t size() const;
  int copies() const { return static_cast<int>(rings_.size()); }
  /// Copy `copy`'s next step: what it observed and did, its reward and next observation (the
  /// actions valid there, where kept), whether the episode terminated, and whether it ended
  /// (terminated or truncated: the copy's next step starts an episode).
  void add(int copy, std::span<const float> observation, std::span<const int> actions,
           std::span<const float> rewards, std::span<const float> next_observation, bool terminated,
           bool ended, std::span<const std::uint8_t> next_mask = {});
  /// `sequences` chunks into `out`, each drawn by a uniformly drawn step.
  void sample(int sequences, const SequenceDef& def, Rng& rng, SequenceBatch& out) const;

  void save(StateWriter& w) const;
  void load(StateReader& r, int actions);

 private:
  struct Ring {
    std::size_t next = 0, size = 0;
    int episode_step = 0;  ///< the in-episode index of the next step added
    std::vector<float> observations, next_observations, rewards;
    std::vector<int> actions, episode_steps;
    std::vector<std::uint8_t> terminated, ended, next_masks;
  };
  /// The slot of the i-th oldest step of `ring`.
  std::size_t slot(const Ring& ring, std::size_t i) const {
    return (ring.next + per_ring_ - ring.size + i) % per_ring_;
  }

  std::size_t per_ring_;
  std::size_t d_, mask_size_, actions_, rewards_;
  std::vector<Ring> rings_;
};

}  // namespace marl::rl
