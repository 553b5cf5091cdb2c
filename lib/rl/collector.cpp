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
  joints_.assign(K * n, 0);
  rewards_.assign(K * n, 0.0);
  status_.resize(K);
  ended_.resize(K);
}

void Collector::save(StateWriter& w) const {
  w.put(episodes_);
  w.put(last_return_);
  w.put_vector(returns_);
  copies_->save(w);
}

void Collector::restore(StateReader& r, long long steps) {
  steps_ = steps;
  episodes_ = r.get_in<long long>(0, steps, "episode");
  last_return_ = r.get<double>();
  r.get_vector(returns_);
  if (returns_.size() != static_cast<std::size_t>(size())) {
    r.fail("holds another number of environment copies than this run's");
  }
  copies_->restore(r);
}

}  // namespace marl::rl
