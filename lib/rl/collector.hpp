#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include "core/algorithm.hpp"
#include "core/checkpoint.hpp"
#include "core/vector_environment.hpp"
#include "rl/learner_parts.hpp"

namespace marl::rl {

/// The copies of a learner's collection `def`: the run's own environment on the run's
/// "environment" stream (one copy), or that many copies from the run's factory, copy k on
/// substream(a draw of that stream, k).
std::unique_ptr<VectorEnvironment> make_copies(RunContext& ctx, const CollectionDef& def);

/// Where a learner's transitions come from, round by round: the run's own environment on the
/// run's "environment" stream (copies = 1: the same run as a learner stepping it directly), or
/// `copies` copies of it stepped together, copy k on substream(environment seed, k), the same
/// for any thread count. A round steps every copy once; its first `counted` steps are the run's
/// next environment steps, in copy order (the run's last round may count fewer than the copies:
/// the others step too, but their steps are dropped). The collector keeps the episode count,
/// each copy's return so far and the last finished episode's, and checkpoints them with the
/// copies' episodes.
class Collector {
 public:
  /// The collection `def` of a run of `total_steps` environment steps.
  Collector(RunContext& ctx, const CollectionDef& def, long long total_steps);

  /// The copies, to observe and choose from.
  VectorEnvironment& copies() { return *copies_; }
  /// The number of copies.
  int size() const { return copies_->size(); }
  /// Environment steps counted so far.
  long long steps() const { return steps_; }
  /// Episodes finished so far.
  long long episodes() const { return episodes_; }
  /// The team return of the last finished episode (NaN before the first).
  double last_return() const { return last_return_; }

  /// A finished episode, for the training statistics.
  struct FinishedEpisode {
    long long step = 0;      ///< the environment step that ended it
    double team_return = 0;  ///< its undiscounted team return
    long long length = 0;    ///< its steps
  };
  /// Keeps each finished episode until it is taken (the training statistics are on).
  void record_episodes(bool on) { record_ = on; }
  /// Hands every recorded episode that ended by step `step` to `take(episode)`, in the order
  /// they ended, and forgets them.
  template <class Take>
  void take_episodes(long long step, Take&& take) {
    std::size_t n = 0;
    while (n < finished_.size() && finished_[n].step <= step) take(finished_[n++]);
    finished_.erase(finished_.begin(), finished_.begin() + static_cast<std::ptrdiff_t>(n));
  }

  /// Resets every copy (the start of a run that was not restored).
  void start() { copies_->reset(); }

  /// A round is act(), then hand_over(). The first half: `choose(counted, joints)` writes every
  /// copy's joint action (copy k at joints[k * agents, (k + 1) * agents)); the copies step. It
  /// touches only the copies and the round's own buffers, so a learner may update meanwhile (a
  /// pipelined run).
  template <class Choose>
  void act(Choose&& choose) {
    counting_ = static_cast<int>(std::min<long long>(size(), total_steps_ - steps_));
    choose(counting_, std::span<int>(joints_));
    copies_->step(joints_, rewards_, status_);
  }

  /// The second half: `store(k, joint, rewards, status)` sees each counted copy's transition
  /// while the copy is still where the step left it; the copies whose episode ended are reset
  /// and handed to `restart(k)`; then the counts move on. Returns the steps counted.
  template <class Store, class Restart>
  int hand_over(Store&& store, Restart&& restart) {
    const int counted = counting_;
    const auto n = static_cast<std::size_t>(copies_->agents());
    std::fill(ended_.begin(), ended_.end(), StepStatus{});
    for (int k = 0; k < counted; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const std::span<const double> rewards{rewards_.data() + uk * n, n};
      double team = 0;
      for (double r : rewards) team += r;
      returns_[uk] += team;
      ++lengths_[uk];
      store(k, std::span<const int>(joints_.data() + uk * n, n), rewards, status_[uk]);
      if (status_[uk].terminated || status_[uk].truncated) {
        last_return_ = returns_[uk];
        if (record_) finished_.push_back({steps_ + k + 1, returns_[uk], lengths_[uk]});
        returns_[uk] = 0;
        lengths_[uk] = 0;
        ++episodes_;
        ended_[uk] = status_[uk];
      }
    }
    copies_->reset_finished(ended_);
    for (int k = 0; k < counted; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      if (ended_[uk].terminated || ended_[uk].truncated) restart(k);
    }
    steps_ += counted;
    return counted;
  }

  /// The counts, returns and every copy's episode so far, both ways (restoring replays the
  /// copies' episodes). A checkpoint is taken between rounds, before the last.
  void state(StateArchive& a);

 private:
  std::unique_ptr<VectorEnvironment> copies_;
  long long total_steps_;
  long long steps_ = 0, episodes_ = 0;
  int counting_ = 0;  ///< the steps the round between act() and hand_over() counts
  double last_return_;
  std::vector<double> returns_;
  std::vector<long long> lengths_;  ///< each copy's steps so far in its episode
  bool record_ = false;
  std::vector<FinishedEpisode> finished_;  ///< recorded, not yet taken
  std::vector<int> joints_;
  std::vector<double> rewards_;
  std::vector<StepStatus> status_, ended_;
};

}  // namespace marl::rl
