#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/environment.hpp"
#include "core/episode_record.hpp"
#include "core/rng.hpp"

namespace marl {

/// K copies of an environment stepped together, each on its own random stream (copy k draws
/// from substream(seed, k)), by a pool of threads that lives as long as the vector: copy k's
/// episode is the same whichever thread steps it, so results do not depend on the thread count.
/// A step leaves finished copies as they ended, so that a collector can read their last
/// observation (the s' of its transition); reset_finished() then starts their next episodes.
class VectorEnvironment {
 public:
  /// Makes one copy.
  using Factory = std::function<std::unique_ptr<Environment>()>;

  /// `copies` environments from `make`, stepped by `threads` threads (the caller's included).
  /// (0 threads: one per core; never more threads than copies.)
  VectorEnvironment(const Factory& make, int copies, std::uint64_t seed, int threads);
  /// One copy that is `env` itself (not owned), drawing from `rng`, stepped on the caller's
  /// thread: a learner's one-environment run through this vector is the run without it.
  VectorEnvironment(Environment& env, Rng rng);
  /// Stops and joins the pool.
  ~VectorEnvironment();
  VectorEnvironment(const VectorEnvironment&) = delete;             ///< the pool holds `this`
  VectorEnvironment& operator=(const VectorEnvironment&) = delete;  ///< the pool holds `this`

  /// The number of copies.
  int size() const { return static_cast<int>(envs_.size()); }
  /// Agents per copy.
  int agents() const { return agents_; }
  /// Threads stepping the copies, the caller's included.
  int threads() const { return threads_; }
  /// Copy k, to observe.
  const Environment& env(int k) const { return *envs_[static_cast<std::size_t>(k)]; }
  /// Copy k.
  Environment& env(int k) { return *envs_[static_cast<std::size_t>(k)]; }

  /// Resets every copy (in parallel).
  void reset();
  /// Steps copy k with joint_actions[k * agents, (k + 1) * agents), writing its rewards at the
  /// same place and its status at status[k].
  void step(std::span<const int> joint_actions, std::span<double> rewards,
            std::span<StepStatus> status);
  /// The same for the copies whose `active` flag is set (one per copy); the others stand still
  /// and keep their status.
  void step(std::span<const int> joint_actions, std::span<double> rewards,
            std::span<StepStatus> status, std::span<const std::uint8_t> active);
  /// Resets (in parallel) every copy whose status says its episode ended.
  void reset_finished(std::span<const StepStatus> status);

  /// Every copy's stream and episode so far.
  void save(StateWriter& w) const;
  /// Reads what save() wrote and replays each copy's episode, leaving the copies and their
  /// streams as they were at save(); a replay that ends elsewhere fails on `r`.
  void restore(StateReader& r);

 private:
  void run(const std::function<void(int copy)>& work);
  void worker(int t);

  std::vector<std::unique_ptr<Environment>> owned_;
  std::vector<Environment*> envs_;
  std::vector<Rng> rngs_;
  std::vector<EpisodeRecord> records_;
  int agents_ = 1;
  int threads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* work_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace marl
