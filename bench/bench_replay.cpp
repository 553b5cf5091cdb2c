// Prioritized replay's sum tree at capacity 2^20: sampling a batch of 32 and updating 32
// priorities, against the baseline of a linear prefix-sum scan per draw in the same process.
#include <benchmark/benchmark.h>

#include <vector>

#include "rl/replay.hpp"

namespace {

constexpr std::size_t kCapacity = 1u << 20;

marl::rl::Replay& filled() {
  static marl::rl::Replay replay = [] {
    marl::rl::ReplayDef def;
    def.capacity = kCapacity;
    def.prioritized = true;
    marl::rl::Replay r(def, 1);
    const float o[] = {0.0f};
    for (std::size_t i = 0; i < kCapacity; ++i) r.add(o, 0, 0.0f, o, false);
    marl::Rng rng(1);
    std::vector<std::size_t> idx(kCapacity);
    std::vector<double> td(kCapacity);
    for (std::size_t i = 0; i < kCapacity; ++i) {
      idx[i] = i;
      td[i] = rng.uniform();
    }
    r.update_priorities(idx, td);
    return r;
  }();
  return replay;
}

void BM_SampleBatch32(benchmark::State& state) {
  marl::rl::Replay& replay = filled();
  marl::Rng rng(2);
  marl::rl::ReplaySample sample;
  for (auto _ : state) {
    replay.sample(32, rng, sample);
    benchmark::DoNotOptimize(sample.indices.data());
  }
  state.SetItemsProcessed(state.iterations() * 32);
}

void BM_UpdatePriorities32(benchmark::State& state) {
  marl::rl::Replay& replay = filled();
  marl::Rng rng(3);
  std::vector<std::size_t> idx(32);
  std::vector<double> td(32);
  for (auto _ : state) {
    for (std::size_t k = 0; k < 32; ++k) {
      idx[k] = static_cast<std::size_t>(rng.below(kCapacity));
      td[k] = rng.uniform();
    }
    replay.update_priorities(idx, td);
  }
  state.SetItemsProcessed(state.iterations() * 32);
}

// Baseline: the same 32 stratified draws by scanning the priorities linearly.
void BM_SampleBatch32LinearScan(benchmark::State& state) {
  marl::rl::Replay& replay = filled();
  std::vector<double> p(kCapacity);
  double total = 0;
  for (std::size_t i = 0; i < kCapacity; ++i) total += p[i] = replay.priority(i);
  marl::Rng rng(2);
  std::vector<std::size_t> out(32);
  for (auto _ : state) {
    for (std::size_t k = 0; k < 32; ++k) {
      const double mass = total / 32 * (static_cast<double>(k) + rng.uniform());
      double prefix = 0;
      std::size_t i = 0;
      while (i + 1 < kCapacity && prefix + p[i] <= mass) prefix += p[i++];
      out[k] = i;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 32);
}

BENCHMARK(BM_SampleBatch32);
BENCHMARK(BM_UpdatePriorities32);
BENCHMARK(BM_SampleBatch32LinearScan);

}  // namespace

BENCHMARK_MAIN();
