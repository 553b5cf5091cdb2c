// One VDN update of configs/uav_area10_cnn.yaml's network in C++ on libtorch: the peer of
// bench_team's BM_VdnCnnUpdate and of cnn_update_torch.py beside it, operation for operation
// the same work (the same layers, batch, double-DQN targets, Huber loss and Adam, one thread).
//   cnn_update_libtorch --agents 4 [--batch 32] [--seconds 3]
// Prints one JSON line: agents, batch, updates, ms_per_update (median of five timed spells),
// threads.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace {

torch::nn::Sequential network(int channels, int actions) {
  return torch::nn::Sequential(
      torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, 16, 3)), torch::nn::ReLU(),
      torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)),
      torch::nn::Conv2d(torch::nn::Conv2dOptions(16, 16, 3)), torch::nn::ReLU(),
      torch::nn::Flatten(), torch::nn::Linear(16 * 3 * 3, 64), torch::nn::ReLU(),
      torch::nn::Linear(64, actions));
}

// The target network takes the online one's parameters.
void copy_into(torch::nn::Sequential& from, torch::nn::Sequential& to) {
  torch::NoGradGuard no_grad;
  const auto src = from->parameters();
  auto dst = to->parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

}  // namespace

int main(int argc, char** argv) {
  int agents = 4, batch = 32;
  double seconds = 3.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "cnn_update_libtorch: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--agents") {
      agents = std::stoi(v);
    } else if (a == "--batch") {
      batch = std::stoi(v);
    } else if (a == "--seconds") {
      seconds = std::stod(v);
    } else {
      std::fprintf(stderr, "cnn_update_libtorch: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  torch::set_num_threads(1);
  torch::manual_seed(0);
  const int n = agents, B = batch, actions = 6, channels = 5 + n;
  const double gamma = 0.95;
  auto online = network(channels, actions), target = network(channels, actions);
  copy_into(online, target);
  torch::optim::Adam opt(online->parameters(), torch::optim::AdamOptions(5e-4));
  const torch::Tensor x = torch::rand({n * B, channels, 12, 12});
  const torch::Tensor x_next = torch::rand({n * B, channels, 12, 12});
  const torch::Tensor chosen = torch::randint(0, actions, {n * B, 1});
  const torch::Tensor reward = torch::randn({B});
  const torch::Tensor done = torch::zeros({B});

  const auto update = [&] {
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      const torch::Tensor best = online->forward(x_next).argmax(1, true);
      const torch::Tensor bootstrap = target->forward(x_next).gather(1, best).view({n, B}).sum(0);
      y = reward + gamma * (1 - done) * bootstrap;
    }
    const torch::Tensor q_tot = online->forward(x).gather(1, chosen).view({n, B}).sum(0);
    const torch::Tensor loss = torch::smooth_l1_loss(q_tot, y);
    opt.zero_grad();
    loss.backward();
    opt.step();
  };

  for (int k = 0; k < 5; ++k) update();
  std::vector<double> spells;
  long long total = 0;
  using clock = std::chrono::steady_clock;
  for (int k = 0; k < 5; ++k) {
    long long count = 0;
    const auto start = clock::now();
    double elapsed = 0;
    while (elapsed < seconds / 5) {
      update();
      ++count;
      elapsed = std::chrono::duration<double>(clock::now() - start).count();
    }
    spells.push_back(elapsed / static_cast<double>(count) * 1e3);
    total += count;
  }
  std::sort(spells.begin(), spells.end());
  std::printf(
      "{\"agents\": %d, \"batch\": %d, \"updates\": %lld, \"ms_per_update\": %.6f, "
      "\"threads\": %d}\n",
      n, B, total, spells[2], torch::get_num_threads());
  return 0;
}
