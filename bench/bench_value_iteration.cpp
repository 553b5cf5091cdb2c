// Bellman sweeps per second: the compiled (flattened) model that ValueIteration uses, against
// the baseline of asking the TabularModel for every row in every sweep. Both run on the same
// open N x N grid world in the same process, so their ratio is the speed-up.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "envs/gridworld.hpp"
#include "rl/tabular.hpp"

namespace {

marl::envs::GridWorldModel open_grid(int n) {
  std::string text;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const char cell = (r == n - 1 && c == 0) ? '2' : (r == 0 && c == n - 1) ? '3' : '0';
      text += cell;
      text += c + 1 < n ? ' ' : '\n';
    }
  }
  return marl::envs::GridWorldModel(marl::envs::parse_grid_map(text, "bench"),
                                    marl::envs::GridWorldDef{});
}

void BM_SweepCompiledModel(benchmark::State& state) {
  const auto model = open_grid(static_cast<int>(state.range(0)));
  const marl::rl::CompiledModel m = marl::rl::compile_model(model);
  const std::size_t rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  std::vector<double> q(rows, 0.0), q_next(rows), v(static_cast<std::size_t>(m.num_states));
  for (auto _ : state) {
    benchmark::DoNotOptimize(marl::rl::bellman_sweep(m, 0.95, q, q_next, v));
    q.swap(q_next);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rows));
  state.counters["states"] = m.num_states;
}

// Baseline: the textbook loop over the model's virtual transitions() every sweep.
void BM_SweepThroughModel(benchmark::State& state) {
  const auto model = open_grid(static_cast<int>(state.range(0)));
  const int S = model.num_states(), A = model.num_actions();
  const std::size_t rows = static_cast<std::size_t>(S) * A;
  std::vector<double> q(rows, 0.0), q_next(rows), v(static_cast<std::size_t>(S));
  std::vector<marl::Transition> out;
  for (auto _ : state) {
    for (int s = 0; s < S; ++s) {
      const double* row = q.data() + static_cast<std::size_t>(s) * A;
      v[static_cast<std::size_t>(s)] = model.is_terminal(s) ? 0.0 : *std::max_element(row, row + A);
    }
    double residual = 0;
    for (int s = 0; s < S; ++s) {
      for (int a = 0; a < A; ++a) {
        model.transitions(s, a, out);
        double value = 0;
        if (!model.is_terminal(s)) {
          for (const auto& t : out) {
            value += t.probability * (t.reward + 0.95 * v[static_cast<std::size_t>(t.next_state)]);
          }
        }
        const std::size_t r = static_cast<std::size_t>(s) * A + a;
        residual = std::max(residual, std::abs(value - q[r]));
        q_next[r] = value;
      }
    }
    benchmark::DoNotOptimize(residual);
    q.swap(q_next);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rows));
  state.counters["states"] = S;
}

BENCHMARK(BM_SweepCompiledModel)->Arg(16)->Arg(128);
BENCHMARK(BM_SweepThroughModel)->Arg(16)->Arg(128);

}  // namespace

BENCHMARK_MAIN();
