#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "core/rng.hpp"
#include "rl/sum_tree.hpp"

namespace marl {
class SectionValues;
}  // namespace marl

namespace marl::rl {

struct ReplayDef {
  std::size_t capacity = 10000;  ///< the report's memory size; FIFO beyond it
  bool prioritized = false;
  /// Proportional prioritization (Schaul et al. 2016): p_i = (|delta_i| + eps)^alpha, sampled with
  /// P(i) = p_i / sum_k p_k, weights w_i = (N P(i))^-beta normalised by the largest weight.
  double alpha = 0.6;
  double beta0 = 0.4;  ///< annealed linearly to 1 over beta_steps samples, then held
  long long beta_steps = 100000;
  double eps = 1e-6;
  enum class Normalize { Memory, Batch } normalize = Normalize::Memory;
};

/// The `replay:` section, for any learner with a replay memory; `replay_section(sections)` reads
/// it (its defaults when the config leaves it out) and marks it used.
const Fields<ReplayDef>& replay_fields();

/// Refuses, with an InputError about replay.capacity at the `replay:` section, a replay memory
/// of `bytes` that would not fit the memory budget (the learners' builders call it, before any
/// memory is allocated).
void require_replay_memory(double bytes, const SectionValues& sections);
/// The `replay:` section of a learner whose minibatches draw `batch_size` items from it: a batch
/// larger than the memory is refused on `batch_size` of the learner's section `p`.
const ReplayDef& replay_section(const SectionValues& sections, int batch_size, const Params& p);

/// The most rewards one transition may sum (the n_step key's range).
inline constexpr int kMaxSteps = 100;

struct ReplaySample {
  std::vector<std::size_t> indices;
  std::vector<float> weights;  ///< importance-sampling weights (1 for uniform replay)
  std::vector<double> masses;  ///< scratch: the stratified draws of prioritized sampling
};

/// The index side of a replay memory, shared by the single-agent and the team memories: which
/// slot the next transition goes to (FIFO beyond the capacity), and uniform or proportional
/// prioritized sampling over the filled slots (a sum tree; new transitions get the current
/// maximum priority; stratified sampling over `batch` equal ranges of the total).
class ReplayIndex {
 public:
  explicit ReplayIndex(ReplayDef def);

  const ReplayDef& def() const { return def_; }
  std::size_t size() const { return size_; }
  /// The slot for a new transition (overwriting the oldest when full), at the maximum priority.
  std::size_t push();
  /// Draws `batch` indices (with replacement); advances beta's annealing by one step.
  void sample(std::size_t batch, Rng& rng, ReplaySample& out);
  /// p_i = (|delta_i| + eps)^alpha for the sampled indices (prioritized replay only).
  void update_priorities(std::span<const std::size_t> indices, std::span<const double> td_errors);
  double beta() const;
  /// Prioritized replay only (uniform replay keeps no priorities).
  double priority(std::size_t index) const { return tree_.get(index); }
  /// Into and back from a checkpoint (an index of the same capacity).
  void save(StateWriter& w) const;
  void load(StateReader& r);

 private:
  ReplayDef def_;
  std::size_t next_ = 0, size_ = 0;
  long long samples_drawn_ = 0;
  double max_priority_ = 1.0;
  SumTree tree_;
};

/// Experience replay (report sections 4.12 and 4.14): a FIFO memory of transitions
/// (s, a, r, s', terminal) over a ReplayIndex.
class Replay {
 public:
  /// Transitions whose observations have `observation_size` numbers; with `mask_size` > 0 each
  /// also keeps the mask of the actions valid in s' (for a TD target over valid actions only).
  Replay(ReplayDef def, int observation_size, int mask_size = 0);
  /// The bytes such a memory allocates.
  static double bytes(const ReplayDef& def, int observation_size, int mask_size);
  /// Into and back from a checkpoint (a memory of the same capacity and sizes, whose actions
  /// are below `actions`); anything a checkpoint of this memory cannot hold fails on `r`.
  void save(StateWriter& w) const;
  void load(StateReader& r, int actions);

  const ReplayDef& def() const { return index_.def(); }
  std::size_t size() const { return index_.size(); }
  /// One transition; an n-step one (rl/n_step.hpp) holds the discounted sum of `steps` rewards
  /// and bootstraps from the state `steps` steps on, with gamma^steps.
  void add(std::span<const float> observation, int action, float reward,
           std::span<const float> next_observation, bool terminal,
           std::span<const std::uint8_t> next_mask = {}, int steps = 1);
  /// See ReplayIndex.
  void sample(std::size_t batch, Rng& rng, ReplaySample& out) { index_.sample(batch, rng, out); }
  void update_priorities(std::span<const std::size_t> indices, std::span<const double> td_errors) {
    index_.update_priorities(indices, td_errors);
  }
  double beta() const { return index_.beta(); }
  double priority(std::size_t index) const { return index_.priority(index); }

  std::span<const float> observation(std::size_t i) const {
    return {observations_.data() + i * stride_, stride_};
  }
  std::span<const float> next_observation(std::size_t i) const {
    return {next_observations_.data() + i * stride_, stride_};
  }
  int action(std::size_t i) const { return actions_[i]; }
  float reward(std::size_t i) const { return rewards_[i]; }
  bool terminal(std::size_t i) const { return terminals_[i] != 0; }
  /// The rewards summed in reward(i): the bootstrap is discounted by gamma^steps(i).
  int steps(std::size_t i) const { return steps_[i]; }
  std::size_t mask_size() const { return mask_size_; }
  /// The actions valid in s' (mask_size() > 0 only).
  std::span<const std::uint8_t> next_mask(std::size_t i) const {
    return {next_masks_.data() + i * mask_size_, mask_size_};
  }

 private:
  ReplayIndex index_;
  std::size_t stride_;
  std::vector<float> observations_, next_observations_, rewards_;
  std::vector<int> actions_;
  std::vector<std::uint8_t> terminals_, steps_;
  std::size_t mask_size_;
  std::vector<std::uint8_t> next_masks_;
};

}  // namespace marl::rl
