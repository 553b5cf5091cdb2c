// Bellman sweeps per second: the compiled (flattened) model that ValueIteration uses, against
// the baseline of asking the TabularModel for every row in every sweep. Both run on the same
// open N x N grid world in the same process, so their ratio is the speed-up. Then the sweep on 1
// and 2 threads against the memory roofline: the STREAM triad a[i] = b[i] + s c[i] on arrays far
// larger than the caches gives the machine's bandwidth, and the sweep's bytes moved per second
// (the arrays it must stream, counted below) are reported as a share of it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/parallel.hpp"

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

// The bytes one sweep must move through memory at least (what does not fit in the caches):
// state_values reads Q and writes V; the backup reads per row its offset, expected reward, Q and
// writes Q' (and reads the valid flag where some actions are invalid), and per outcome its next
// state and probability. The V gathers are left out (V is an eighth of Q and mostly cached).
double sweep_bytes(const marl::rl::CompiledModel& m) {
  const double rows = static_cast<double>(m.num_states) * m.num_actions;
  const double outcomes = static_cast<double>(m.next_state.size());
  return rows * sizeof(double) + m.num_states * (sizeof(double) + 1.0) +
         rows * (sizeof(int) + 3 * sizeof(double) + (m.valid.empty() ? 0.0 : 1.0)) +
         outcomes * (sizeof(int) + sizeof(double));
}

// Sweeps of a 1024 x 1024 open grid (4.2 million rows, 12 million outcomes; 0.3 GB) on
// range(0) threads, with the bytes moved per second.
void BM_SweepLargeGrid(benchmark::State& state) {
  static const marl::rl::CompiledModel m = marl::rl::compile_model(open_grid(1024));
  const int threads = static_cast<int>(state.range(0));
  const std::size_t rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  std::vector<double> q(rows, 0.0), q_next(rows), v(static_cast<std::size_t>(m.num_states));
  for (auto _ : state) {
    benchmark::DoNotOptimize(marl::rl::bellman_sweep(m, 0.95, q, q_next, v, threads));
    q.swap(q_next);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rows));
  state.counters["bytes_per_second"] = benchmark::Counter(
      sweep_bytes(m) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes_per_backup"] = sweep_bytes(m) / static_cast<double>(rows);
}

// The STREAM triad on 3 x 128 MB arrays, split between range(0) threads as the sweep is: 24
// bytes counted per element, as STREAM counts them.
void BM_StreamTriad(benchmark::State& state) {
  constexpr std::size_t n = std::size_t{1} << 24;
  const int threads = static_cast<int>(state.range(0));
  static std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : state) {
    marl::parallel_for_threads(threads, [&](int t) {
      const marl::Share part = marl::share_of(n, t, threads);
      for (std::size_t i = part.begin; i < part.end; ++i) a[i] = b[i] + 3.0 * c[i];
    });
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_second"] = benchmark::Counter(
      24.0 * n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_SweepCompiledModel)->Arg(16)->Arg(128);
BENCHMARK(BM_SweepLargeGrid)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StreamTriad)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SweepThroughModel)->Arg(16)->Arg(128);

}  // namespace

BENCHMARK_MAIN();
