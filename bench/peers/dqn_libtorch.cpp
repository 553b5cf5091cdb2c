// DQN with proportional prioritized replay on CartPole-v1 in C++ on libtorch: the peer of
// marl-run's configs/cartpole_dqn.yaml and of dqn_torch.py beside it, line for line the same
// algorithm (bench/peers/README.md).
//   dqn_libtorch --steps 20000 --seed 0 [--uniform] [--batch 32] [--width 64]
// Prints one JSON line: steps, wall_s (first reset to the end of the final evaluation),
// steps_per_s, eval_return_mean (greedy, 10 episodes), threads.
#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using Obs = std::array<float, 4>;

// Gymnasium's CartPole-v1: Euler integration, 500-step episodes, +1 per step.
class CartPole {
 public:
  explicit CartPole(std::uint64_t seed) : rng_(seed) {}
  Obs reset() {
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (double& v : s_) v = u(rng_);
    t_ = 0;
    return obs();
  }
  // Returns {terminated, truncated}.
  std::pair<bool, bool> step(int a) {
    constexpr double g = 9.8, mc = 1.0, mp = 0.1, total = mc + mp, len = 0.5, pml = mp * len;
    constexpr double tau = 0.02, theta_limit = 12 * 2 * M_PI / 360, x_limit = 2.4;
    const double force = a == 1 ? 10.0 : -10.0;
    const double cos_t = std::cos(s_[2]), sin_t = std::sin(s_[2]);
    const double temp = (force + pml * s_[3] * s_[3] * sin_t) / total;
    const double theta_acc =
        (g * sin_t - cos_t * temp) / (len * (4.0 / 3.0 - mp * cos_t * cos_t / total));
    const double x_acc = temp - pml * theta_acc * cos_t / total;
    s_[0] += tau * s_[1];
    s_[1] += tau * x_acc;
    s_[2] += tau * s_[3];
    s_[3] += tau * theta_acc;
    ++t_;
    const bool terminated = std::abs(s_[0]) > x_limit || std::abs(s_[2]) > theta_limit;
    return {terminated, t_ >= 500};
  }
  Obs obs() const {
    return {static_cast<float>(s_[0]), static_cast<float>(s_[1]), static_cast<float>(s_[2]),
            static_cast<float>(s_[3])};
  }

 private:
  std::mt19937_64 rng_;
  std::array<double, 4> s_{};
  int t_ = 0;
};

// Priorities in a binary tree: sampling by prefix sum and updates in O(log N).
class SumTree {
 public:
  explicit SumTree(std::size_t capacity) {
    while (size_ < capacity) size_ *= 2;
    sums_.assign(2 * size_, 0.0);
    mins_.assign(2 * size_, std::numeric_limits<double>::infinity());
  }
  void set(std::size_t i, double p) {
    std::size_t j = i + size_;
    sums_[j] = mins_[j] = p;
    for (j /= 2; j >= 1; j /= 2) {
      sums_[j] = sums_[2 * j] + sums_[2 * j + 1];
      mins_[j] = std::min(mins_[2 * j], mins_[2 * j + 1]);
    }
  }
  std::size_t find(double mass) const {
    std::size_t j = 1;
    while (j < size_) {
      if (mass < sums_[2 * j]) {
        j = 2 * j;
      } else {
        mass -= sums_[2 * j];
        j = 2 * j + 1;
      }
    }
    return j - size_;
  }
  double get(std::size_t i) const { return sums_[i + size_]; }
  double total() const { return sums_[1]; }
  double min() const { return mins_[1]; }

 private:
  std::size_t size_ = 1;
  std::vector<double> sums_, mins_;
};

// FIFO memory; proportional prioritization (Schaul et al. 2016) with stratified sampling, new
// transitions at the largest priority so far, weights normalized by the memory's smallest
// priority, beta annealed from 0.4 to 1 over 100,000 samples.
struct Replay {
  static constexpr std::size_t kCapacity = 10000;
  static constexpr double kAlpha = 0.6, kBeta0 = 0.4, kBetaSteps = 100000, kEps = 1e-6;
  bool prioritized;
  std::vector<Obs> obs = std::vector<Obs>(kCapacity), next_obs = std::vector<Obs>(kCapacity);
  std::vector<std::int64_t> actions = std::vector<std::int64_t>(kCapacity);
  std::vector<float> rewards = std::vector<float>(kCapacity),
                     terminal = std::vector<float>(kCapacity);
  std::size_t next = 0, size = 0;
  long long drawn = 0;
  double max_priority = 1.0;
  SumTree tree{kCapacity};

  void add(const Obs& o, int a, float r, const Obs& o2, bool term) {
    if (prioritized) tree.set(next, max_priority);
    obs[next] = o;
    actions[next] = a;
    rewards[next] = r;
    next_obs[next] = o2;
    terminal[next] = term ? 1.0f : 0.0f;
    next = (next + 1) % kCapacity;
    size = std::min(size + 1, kCapacity);
  }
  double beta() const { return kBeta0 + (1 - kBeta0) * std::min(1.0, drawn / kBetaSteps); }
  void sample(int batch, std::mt19937_64& rng, std::vector<std::size_t>& idx,
              std::vector<float>& w) {
    idx.resize(static_cast<std::size_t>(batch));
    w.assign(static_cast<std::size_t>(batch), 1.0f);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (!prioritized) {
      std::uniform_int_distribution<std::size_t> pick(0, size - 1);
      for (auto& i : idx) i = pick(rng);
    } else {
      const double segment = tree.total() / batch;
      for (int k = 0; k < batch; ++k)
        idx[static_cast<std::size_t>(k)] = tree.find(segment * (k + u(rng)));
      for (int k = 0; k < batch; ++k) {
        w[static_cast<std::size_t>(k)] = static_cast<float>(
            std::pow(tree.get(idx[static_cast<std::size_t>(k)]) / tree.min(), -beta()));
      }
    }
    ++drawn;
  }
  void update(const std::vector<std::size_t>& idx, const float* td) {
    if (!prioritized) return;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const double p = std::pow(std::abs(static_cast<double>(td[k])) + kEps, kAlpha);
      tree.set(idx[k], p);
      max_priority = std::max(max_priority, p);
    }
  }
};

torch::nn::Sequential network(int width) {
  torch::nn::Sequential net(torch::nn::Linear(4, width), torch::nn::ReLU(),
                            torch::nn::Linear(width, width), torch::nn::ReLU(),
                            torch::nn::Linear(width, 2));
  for (auto& m : net->modules(false)) {
    if (auto* lin = m->as<torch::nn::Linear>()) {
      torch::nn::init::xavier_uniform_(lin->weight);
      torch::nn::init::zeros_(lin->bias);
    }
  }
  return net;
}

void copy_into(torch::nn::Sequential& from, torch::nn::Sequential& to) {
  torch::NoGradGuard no_grad;
  auto src = from->parameters();
  auto dst = to->parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

int greedy(torch::nn::Sequential& net, const Obs& o) {
  torch::NoGradGuard no_grad;
  const auto q = net->forward(torch::from_blob(const_cast<float*>(o.data()), {4}));
  return static_cast<int>(q.argmax().item<std::int64_t>());
}

double evaluate(torch::nn::Sequential& net, int episodes, std::uint64_t seed) {
  CartPole env(seed);
  double total = 0;
  for (int e = 0; e < episodes; ++e) {
    Obs o = env.reset();
    for (bool done = false; !done;) {
      const auto [terminated, truncated] = env.step(greedy(net, o));
      o = env.obs();
      total += 1.0;
      done = terminated || truncated;
    }
  }
  return total / episodes;
}

}  // namespace

int main(int argc, char** argv) {
  long long steps = 20000, learning_starts = 1000;
  std::uint64_t seed = 0;
  bool uniform = false;
  int batch = 32, width = 64, eval_episodes = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "dqn_libtorch: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::stoll(argv[++i]);
    };
    if (a == "--steps")
      steps = value();
    else if (a == "--seed")
      seed = static_cast<std::uint64_t>(value());
    else if (a == "--uniform")
      uniform = true;
    else if (a == "--batch")
      batch = static_cast<int>(value());
    else if (a == "--width")
      width = static_cast<int>(value());
    else if (a == "--learning-starts")
      learning_starts = value();
    else if (a == "--eval-episodes")
      eval_episodes = static_cast<int>(value());
    else {
      std::fprintf(stderr, "dqn_libtorch: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  torch::set_num_threads(1);
  torch::manual_seed(seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double gamma = 0.99, eps_start = 1.0, eps_end = 0.05, eps_decay = 20000;
  constexpr long long target_every = 500;

  auto online = network(width), target = network(width);
  copy_into(online, target);
  torch::optim::Adam opt(online->parameters(),
                         torch::optim::AdamOptions(5e-4).betas({0.9, 0.999}).eps(1e-8));
  Replay replay{!uniform};
  CartPole env(seed + 1);
  std::vector<std::size_t> idx;
  std::vector<float> w;
  auto obs_b = torch::empty({batch, 4}), next_b = torch::empty({batch, 4});
  auto act_b = torch::empty({batch, 1}, torch::kLong);
  auto rew_b = torch::empty({batch}), term_b = torch::empty({batch}), w_b = torch::empty({batch});

  const auto start = std::chrono::steady_clock::now();
  Obs o = env.reset();
  for (long long step = 1; step <= steps; ++step) {
    const double eps = eps_start + (eps_end - eps_start) * std::min(1.0, step / eps_decay);
    const int a = u(rng) < eps ? static_cast<int>(rng() % 2) : greedy(online, o);
    const auto [terminated, truncated] = env.step(a);
    const Obs o2 = env.obs();
    // Truncation is not termination: the target still bootstraps from s'.
    replay.add(o, a, 1.0f, o2, terminated);
    o = terminated || truncated ? env.reset() : o2;
    if (step >= learning_starts) {
      replay.sample(batch, rng, idx, w);
      auto* ob = obs_b.data_ptr<float>();
      auto* nb = next_b.data_ptr<float>();
      for (int k = 0; k < batch; ++k) {
        const std::size_t i = idx[static_cast<std::size_t>(k)];
        std::memcpy(ob + 4 * k, replay.obs[i].data(), sizeof(Obs));
        std::memcpy(nb + 4 * k, replay.next_obs[i].data(), sizeof(Obs));
        act_b.data_ptr<std::int64_t>()[k] = replay.actions[i];
        rew_b.data_ptr<float>()[k] = replay.rewards[i];
        term_b.data_ptr<float>()[k] = replay.terminal[i];
        w_b.data_ptr<float>()[k] = w[static_cast<std::size_t>(k)];
      }
      torch::Tensor y;
      {
        // Double DQN (van Hasselt et al. 2016): the online network picks a*, the target values it.
        torch::NoGradGuard no_grad;
        const auto best = online->forward(next_b).argmax(1, true);
        const auto q_next = target->forward(next_b).gather(1, best).squeeze(1);
        y = rew_b + gamma * q_next * (1 - term_b);
      }
      const auto q = online->forward(obs_b).gather(1, act_b).squeeze(1);
      const auto loss = (w_b * torch::smooth_l1_loss(q, y, torch::Reduction::None)).mean();
      opt.zero_grad();
      loss.backward();
      opt.step();
      const auto td = (y - q).detach().contiguous();
      replay.update(idx, td.data_ptr<float>());
    }
    if (step % target_every == 0) copy_into(online, target);
  }
  const double score = evaluate(online, eval_episodes, seed + 2);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "{\"steps\": %lld, \"wall_s\": %.6f, \"steps_per_s\": %.3f, \"eval_return_mean\": %.3f, "
      "\"threads\": %d}\n",
      steps, wall, static_cast<double>(steps) / wall, score, torch::get_num_threads());
  return 0;
}
