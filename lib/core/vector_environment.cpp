#include "core/vector_environment.hpp"

#include <exception>
#include <stdexcept>

#include "core/parallel.hpp"

namespace marl {

VectorEnvironment::VectorEnvironment(const Factory& make, int copies, std::uint64_t seed,
                                     int threads) {
  if (copies < 1) throw std::invalid_argument("a vector of environments needs a copy");
  for (int k = 0; k < copies; ++k) {
    owned_.push_back(make());
    envs_.push_back(owned_.back().get());
    rngs_.push_back(substream(seed, static_cast<std::uint64_t>(k)));
  }
  records_.resize(envs_.size());
  agents_ = envs_[0]->num_agents();
  threads_ = std::clamp(resolve_threads(threads), 1, copies);
  errors_.resize(static_cast<std::size_t>(threads_));
  for (int i = 1; i < threads_; ++i) workers_.emplace_back([this, i] { worker(i); });
}

VectorEnvironment::VectorEnvironment(Environment& env, Rng rng)
    : envs_{&env}, rngs_{rng}, records_(1), agents_(env.num_agents()) {
  errors_.resize(1);
}

VectorEnvironment::~VectorEnvironment() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

// Each thread takes the same contiguous share of the copies every time.
void VectorEnvironment::worker(int t) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* work;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      work = work_;
    }
    const Share s = share_of(envs_.size(), t, threads());
    try {
      for (std::size_t k = s.begin; k < s.end; ++k) (*work)(static_cast<int>(k));
    } catch (...) {
      errors_[static_cast<std::size_t>(t)] = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void VectorEnvironment::run(const std::function<void(int)>& work) {
  {
    std::lock_guard lock(mutex_);
    work_ = &work;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  const Share s = share_of(envs_.size(), 0, threads());
  try {
    for (std::size_t k = s.begin; k < s.end; ++k) work(static_cast<int>(k));
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
  }
  for (auto& e : errors_) {
    if (e) {
      const std::exception_ptr first = e;
      for (auto& other : errors_) other = nullptr;
      std::rethrow_exception(first);
    }
  }
}

void VectorEnvironment::reset() {
  run([this](int copy) {
    const auto k = static_cast<std::size_t>(copy);
    records_[k].reset(*envs_[k], rngs_[k]);
  });
}

void VectorEnvironment::step(std::span<const int> joint_actions, std::span<double> rewards,
                             std::span<StepStatus> status) {
  step(joint_actions, rewards, status, {});
}

void VectorEnvironment::step(std::span<const int> joint_actions, std::span<double> rewards,
                             std::span<StepStatus> status, std::span<const std::uint8_t> active) {
  const auto n = static_cast<std::size_t>(agents_);
  if (joint_actions.size() != envs_.size() * n || rewards.size() != envs_.size() * n ||
      status.size() != envs_.size() || (!active.empty() && active.size() != envs_.size())) {
    throw std::invalid_argument("one joint action, reward block, status and flag per copy");
  }
  run([&](int copy) {
    const auto k = static_cast<std::size_t>(copy);
    if (!active.empty() && !active[k]) return;
    status[k] = records_[k].step(*envs_[k], joint_actions.subspan(k * n, n),
                                 rewards.subspan(k * n, n), rngs_[k]);
  });
}

void VectorEnvironment::reset_finished(std::span<const StepStatus> status) {
  if (status.size() != envs_.size()) throw std::invalid_argument("one status per copy");
  run([&](int copy) {
    const auto k = static_cast<std::size_t>(copy);
    if (status[k].terminated || status[k].truncated) records_[k].reset(*envs_[k], rngs_[k]);
  });
}

void VectorEnvironment::save(StateWriter& w) const {
  w.put(static_cast<std::int64_t>(envs_.size()));
  for (std::size_t k = 0; k < envs_.size(); ++k) records_[k].save(w, rngs_[k]);
}

void VectorEnvironment::restore(StateReader& r) {
  if (r.get<std::int64_t>() != static_cast<std::int64_t>(envs_.size())) {
    r.fail("holds another number of environment copies than this run's");
  }
  for (std::size_t k = 0; k < envs_.size(); ++k) records_[k].restore(r, *envs_[k], rngs_[k]);
}

}  // namespace marl
