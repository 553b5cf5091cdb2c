#include "rl/collector.hpp"

#include <limits>

namespace marl::rl {

std::unique_ptr<VectorEnvironment> make_copies(RunContext& ctx, const CollectionDef& def) {
  Rng stream = ctx.rngs().stream("environment");
  if (def.copies == 1) return std::make_unique<VectorEnvironment>(ctx.env(), stream);
  return std::make_unique<VectorEnvironment>(ctx.environment_factory(), def.copies,
                                             stream.next_u64(), def.threads);
}

Collector::Collector(RunContext& ctx, const CollectionDef& def, long long total_steps)
    : copies_(make_copies(ctx, def)),
      total_steps_(total_steps),
      last_return_(std::numeric_limits<double>::quiet_NaN()) {
  const auto K = static_cast<std::size_t>(copies_->size());
  const auto n = static_cast<std::size_t>(copies_->agents());
  returns_.assign(K, 0.0);
  lengths_.assign(K, 0);
  record_episodes(ctx.training_log_every() > 0);
  joints_.assign(K * n, 0);
  rewards_.assign(K * n, 0.0);
  status_.resize(K);
  ended_.resize(K);
}

void Collector::state(StateArchive& a) {
  a.counter(steps_, 1LL, total_steps_ - 1, "step");
  a.counter(episodes_, 0LL, steps_, "episode");
  a.value(last_return_);
  a.vector(returns_);
  a.vector(lengths_);
  a.require(
      returns_.size() == static_cast<std::size_t>(size()) && lengths_.size() == returns_.size(),
      "holds another number of environment copies than this run's");
  a.vector(finished_);
  a.part(*copies_);
}

}  // namespace marl::rl
