#include "rl/q_network.hpp"

#include <algorithm>
#include <stdexcept>

#include "nn/serialization.hpp"

namespace marl::rl {

QNetwork::QNetwork(const Environment& env, const nn::NetworkDef& spec, QInput input)
    : input_(input), space_(JointActionSpace::of(env)) {
  if (!space_.indexable()) {
    throw std::invalid_argument("a joint-action Q-network needs fewer than 2^31 joint actions");
  }
  std::vector<int> shape = env.state_shape();
  if (input_ == QInput::OneHot) {
    shape = {env.tabular_model()->num_states()};
  } else if (input_ == QInput::Observations) {
    shape = env.observation_shape(0);
    if (env.num_agents() > 1) {
      int total = 0;
      for (int i = 0; i < env.num_agents(); ++i) {
        int size = 1;
        for (int d : env.observation_shape(i)) size *= d;
        total += size;
      }
      shape = {total};
    }
  }
  for (int d : shape) input_size_ *= d;
  input_shape_ =
      shape.size() == 3 ? nn::Shape{shape[0], shape[1], shape[2]} : nn::Shape{input_size_, 1, 1};
  spec_ = spec;
  net_ = std::make_unique<nn::Network<float>>(spec, input_shape_, joint_actions());
  single_.resize(input_size_, 1);
}

QNetwork::QNetwork(const QNetwork& source, Replica)
    : input_(source.input_),
      space_(source.space_),
      input_size_(source.input_size_),
      input_shape_(source.input_shape_),
      spec_(source.spec_),
      net_(std::make_unique<nn::Network<float>>(spec_.forward_only(spec_.batch), input_shape_,
                                                joint_actions())) {
  net_->copy_params_from(*source.net_);
  single_.resize(input_size_, 1);
}

std::unique_ptr<QNetwork> QNetwork::replica() const {
  return std::unique_ptr<QNetwork>(new QNetwork(*this, Replica{}));
}

void QNetwork::encode(const Environment& env, std::span<float> out) const {
  if (input_ == QInput::OneHot) {
    std::fill(out.begin(), out.end(), 0.0f);
    out[static_cast<std::size_t>(env.tabular_state())] = 1.0f;
  } else if (input_ == QInput::State) {
    env.state(out);
  } else {
    std::size_t at = 0;
    for (int i = 0; i < env.num_agents(); ++i) {
      std::size_t size = 1;
      for (int d : env.observation_shape(i)) size *= static_cast<std::size_t>(d);
      env.observe(i, out.subspan(at, size));
      at += size;
    }
  }
}

void QNetwork::decode_action(int joint, std::span<int> per_agent) const {
  space_.decode(joint, per_agent);
}

int QNetwork::greedy(const Environment& env) {
  encode(env, {single_.data(), static_cast<std::size_t>(input_size_)});
  return best_of(net_->forward(single_), 0, env);
}

void QNetwork::greedy_all(std::span<const Environment* const> envs, std::span<int> actions) {
  if (envs.empty()) return;
  const auto d = static_cast<std::size_t>(input_size_);
  batch_.resize(input_size_, static_cast<Eigen::Index>(envs.size()));
  for (std::size_t k = 0; k < envs.size(); ++k) encode(*envs[k], {batch_.data() + k * d, d});
  const auto q = net_->forward(batch_);
  for (std::size_t k = 0; k < envs.size(); ++k) {
    actions[k] = best_of(q, static_cast<Eigen::Index>(k), *envs[k]);
  }
}

int QNetwork::best_of(nn::ConstRef<float> q, Eigen::Index k, const Environment& env) {
  Eigen::Index best = 0;
  if (!env.forbids_masked_actions()) {
    q.col(k).maxCoeff(&best);
    return static_cast<int>(best);
  }
  joint_mask_.resize(static_cast<std::size_t>(joint_actions()));
  joint_mask(env, joint_mask_);
  best = -1;
  for (Eigen::Index a = 0; a < q.rows(); ++a) {
    if (joint_mask_[static_cast<std::size_t>(a)] && (best < 0 || q(a, k) > q(best, k))) best = a;
  }
  if (best < 0) throw std::logic_error("no valid joint action in this state");
  return static_cast<int>(best);
}

void QNetwork::joint_mask(const Environment& env, std::span<std::uint8_t> mask) const {
  const int n = space_.agents();
  agent_mask_.resize(static_cast<std::size_t>(n * space_.max_actions()));
  for (int i = 0; i < n; ++i) {
    env.action_mask(i, {agent_mask_.data() + static_cast<std::size_t>(i * space_.max_actions()),
                        static_cast<std::size_t>(space_.actions(i))});
  }
  per_agent_.resize(static_cast<std::size_t>(n));
  for (int a = 0; a < joint_actions(); ++a) {
    space_.decode(a, per_agent_);
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      ok = agent_mask_[static_cast<std::size_t>(i * space_.max_actions() +
                                                per_agent_[static_cast<std::size_t>(i)])] != 0;
    }
    mask[static_cast<std::size_t>(a)] = ok ? 1 : 0;
  }
}

int QNetwork::random_valid(const Environment& env, Rng& rng) const {
  const int n = space_.agents();
  per_agent_.resize(static_cast<std::size_t>(n));
  agent_mask_.resize(static_cast<std::size_t>(space_.max_actions()));
  for (int i = 0; i < n; ++i) {
    const auto m =
        std::span<std::uint8_t>(agent_mask_.data(), static_cast<std::size_t>(space_.actions(i)));
    env.action_mask(i, m);
    const auto valid = static_cast<std::uint64_t>(std::count(m.begin(), m.end(), std::uint8_t{1}));
    if (valid == 0) throw std::logic_error("an agent has no valid action");
    std::uint64_t pick = rng.below(valid);
    int a = 0;
    while (!m[static_cast<std::size_t>(a)] || pick-- > 0) ++a;
    per_agent_[static_cast<std::size_t>(i)] = a;
  }
  return space_.encode(per_agent_);
}

JointPolicy QNetwork::greedy_policy() {
  return [this](const Environment& e, std::span<int> action) { decode_action(greedy(e), action); };
}

GreedyPolicy QNetwork::load_greedy(const std::filesystem::path& run_dir) {
  nn::load_network(run_dir / "model.bin", *net_);
  return {greedy_policy(), {}, input_ == QInput::State, input_ == QInput::OneHot};
}

}  // namespace marl::rl
