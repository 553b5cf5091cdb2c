// Network speed: forward, and a full training step (forward, masked loss, backward, Adam), for
// the 4-64-64-5 MLP at batch 1, 32 and 256 and a small CNN at batch 32. GFLOP/s counts two
// FLOPs per multiply-add of the layers (bias, activation and optimizer work not counted).
//
// Baselines in the same process: a plain per-sample loop implementation of the same MLP forward
// (what batching and Eigen buy), and a large Eigen matrix product (the practical single-core
// peak of this build on this machine).
#include <benchmark/benchmark.h>

#include <vector>

#include "core/floating_point.hpp"
#include "nn/loss.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"

namespace {

using marl::nn::Matrix;
using marl::nn::Network;
using marl::nn::Shape;

const char* const kMlp = "{layers: [{dense: 64, activation: relu}, {dense: 64, activation: relu}]}";
const char* const kCnn =
    "{layers: [{conv: 8, kernel: 3, activation: relu}, {maxpool: 2}, flatten]}";

struct Setup {
  std::unique_ptr<Network<float>> net;
  std::unique_ptr<marl::nn::Optimizer<float>> opt;
  Matrix<float> x, target, grad;
  std::vector<int> actions;
};

Setup make(const char* topology, Shape input, int batch) {
  Setup s;
  s.net = std::make_unique<Network<float>>(marl::nn::parse_network_def(topology), input, 5);
  marl::Rng rng(1);
  s.net->initialize(rng);
  s.opt =
      std::make_unique<marl::nn::Optimizer<float>>(marl::nn::OptimizerDef{}, s.net->num_params());
  s.x = Matrix<float>::Random(input.size(), batch);
  s.target = Matrix<float>::Random(1, batch);
  s.grad.resize(5, batch);
  for (int i = 0; i < batch; ++i) s.actions.push_back(i % 5);
  return s;
}

// Multiply-adds of one training step per sample: forward, weight gradients, and input
// gradients of every layer but the first.
long long train_macs(const Network<float>& net, long long first_layer_macs) {
  return 3 * net.forward_macs() - first_layer_macs;
}

void set_flops(benchmark::State& state, double flops_per_iteration) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iteration * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MlpForward(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  Setup s = make(kMlp, {4, 1, 1}, batch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.net->forward(s.x).data());
  }
  set_flops(state, 2.0 * static_cast<double>(s.net->forward_macs()) * batch);
  state.SetItemsProcessed(state.iterations() * batch);
}

void BM_MlpTrainStep(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  Setup s = make(kMlp, {4, 1, 1}, batch);
  for (auto _ : state) {
    s.net->zero_grad();
    marl::nn::loss_and_gradient<float>({}, s.net->forward(s.x), s.target, {}, s.actions, s.grad);
    s.net->backward(s.grad);
    s.opt->step(s.net->params(), s.net->grads());
  }
  set_flops(state, 2.0 * static_cast<double>(train_macs(*s.net, 4 * 64)) * batch);
  state.SetItemsProcessed(state.iterations() * batch);
}

void BM_CnnForward(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  Setup s = make(kCnn, {1, 16, 16}, batch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.net->forward(s.x).data());
  }
  set_flops(state, 2.0 * static_cast<double>(s.net->forward_macs()) * batch);
  state.SetItemsProcessed(state.iterations() * batch);
}

void BM_CnnTrainStep(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  Setup s = make(kCnn, {1, 16, 16}, batch);
  for (auto _ : state) {
    s.net->zero_grad();
    marl::nn::loss_and_gradient<float>({}, s.net->forward(s.x), s.target, {}, s.actions, s.grad);
    s.net->backward(s.grad);
    s.opt->step(s.net->params(), s.net->grads());
  }
  set_flops(state, 2.0 * static_cast<double>(train_macs(*s.net, 8 * 9 * 14 * 14)) * batch);
  state.SetItemsProcessed(state.iterations() * batch);
}

// Baseline: the same MLP forward, one sample at a time with plain loops over std::vector.
void BM_MlpForwardNaiveLoops(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  Setup s = make(kMlp, {4, 1, 1}, batch);
  const float* p = s.net->params().data();
  const int sizes[] = {4, 64, 64, 5};
  std::vector<float> a(64), b(64), out(5 * static_cast<std::size_t>(batch));
  for (auto _ : state) {
    for (int n = 0; n < batch; ++n) {
      const float* w = p;
      for (int i = 0; i < 4; ++i) a[static_cast<std::size_t>(i)] = s.x(i, n);
      for (int layer = 0; layer < 3; ++layer) {
        const int in = sizes[layer], o = sizes[layer + 1];
        const float* bias = w + in * o;
        for (int r = 0; r < o; ++r) {
          float sum = bias[r];
          for (int c = 0; c < in; ++c) sum += w[c * o + r] * a[static_cast<std::size_t>(c)];
          b[static_cast<std::size_t>(r)] = layer < 2 && sum < 0 ? 0.0f : sum;
        }
        w = bias + o;
        std::swap(a, b);
      }
      for (int r = 0; r < 5; ++r)
        out[static_cast<std::size_t>(n * 5 + r)] = a[static_cast<std::size_t>(r)];
    }
    benchmark::DoNotOptimize(out.data());
  }
  set_flops(state, 2.0 * static_cast<double>(s.net->forward_macs()) * batch);
  state.SetItemsProcessed(state.iterations() * batch);
}

// The practical peak: a 512 x 512 x 512 float matrix product with this build of Eigen.
void BM_EigenGemmPeak(benchmark::State& state) {
  const int n = 512;
  Matrix<float> a = Matrix<float>::Random(n, n), b = Matrix<float>::Random(n, n), c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  set_flops(state, 2.0 * n * n * static_cast<double>(n));
}

BENCHMARK(BM_MlpForward)->Arg(1)->Arg(32)->Arg(256);
BENCHMARK(BM_MlpForwardNaiveLoops)->Arg(1)->Arg(32)->Arg(256);
BENCHMARK(BM_MlpTrainStep)->Arg(1)->Arg(32)->Arg(256);
BENCHMARK(BM_CnnForward)->Arg(32);
BENCHMARK(BM_CnnTrainStep)->Arg(32);
BENCHMARK(BM_EigenGemmPeak);

}  // namespace

int main(int argc, char** argv) {
  // As in marl-run: denormals would otherwise dominate the repeated training steps.
  marl::flush_denormals_to_zero();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
