#include "marl/policy_actor.hpp"

#include <algorithm>

#include "marl/agent_networks.hpp"
#include "marl/decentralized_policy.hpp"
#include "nn/serialization.hpp"

namespace marl::team {
namespace {

std::size_t uz(long long v) {
  return static_cast<std::size_t>(v);
}

// MAPPO's actor: the agents share one network on their own observation and one-hot id.
class DecentralizedActor final : public PolicyActor {
 public:
  DecentralizedActor(const TeamLayout& layout, const std::vector<int>& actions,
                     const nn::NetworkDef& network)
      : agents_(layout, actions, network, true),
        actions_(actions),
        obs_(uz(layout.observation_size)) {}

  std::string name() const override { return "decentralized"; }
  int columns() const override { return agents_.agents(); }
  int input_size() const override { return agents_.input_size(); }
  bool ratio_per_agent() const override { return true; }

  void encode(const Environment& e, nn::ConstRef<float>, nn::Matrix<float>& in, int k) override {
    const int n = agents_.agents();
    for (int i = 0; i < n; ++i) {
      std::fill(obs_.begin(), obs_.end(), 0.0f);
      const std::vector<int> shape = e.observation_shape(i);
      int size = 1;
      for (int d : shape) size *= d;
      e.observe(i, {obs_.data(), uz(size)});
      agents_.encode(i, obs_, {in.col(k * n + i).data(), uz(in.rows())});
    }
  }
  nn::ConstRef<float> forward(const nn::Matrix<float>& in, int steps) override {
    return agents_.forward(in, steps * agents_.agents());
  }
  int state_size() const override { return agents_.net(0).state_size(); }
  nn::ConstRef<float> forward_sequences(const nn::Matrix<float>& in, int steps, int sequences,
                                        const float* initial,
                                        std::span<const std::uint8_t> resets) override {
    const int n = agents_.agents();
    return agents_.net(0).forward_sequences(in.leftCols(static_cast<Eigen::Index>(steps) * n),
                                            sequences * n, initial, resets);
  }
  nn::ConstRef<float> final_state() const override { return agents_.net(0).final_state(); }
  std::span<float> head(float* base, Eigen::Index rows, int k, int i) const override {
    const Eigen::Index col = static_cast<Eigen::Index>(k) * agents_.agents() + i;
    return {base + col * rows, uz(actions_[uz(i)])};
  }
  void zero_grad() override { agents_.zero_grad(); }
  void learn(const nn::Matrix<float>& grad, int steps, nn::Optimizer<float>& optimizer) override {
    agents_.backward(grad, steps * agents_.agents());
    optimizer.step(agents_.net(0).params(), agents_.net(0).grads());
  }

  GreedyPolicy greedy_policy() override {
    if (state_size() == 0) {
      // Rng unused by the greedy AgentNetworks; held by the returned function.
      auto rng = std::make_shared<Rng>(0);
      JointPolicy inner = as_joint_policy(agents_, *rng);
      return {[inner, rng](const Environment& env, std::span<int> joint) { inner(env, joint); },
              {}};
    }
    // Every agent's gru state, one column each, zero at each episode's start.
    const int n = agents_.agents();
    auto state = std::make_shared<nn::Matrix<float>>(nn::Matrix<float>::Zero(state_size(), n));
    return {[this, state, n](const Environment& env, std::span<int> joint) {
              greedy_in_.resize(agents_.input_size(), n);
              encode(env, greedy_in_.leftCols(0), greedy_in_, 0);  // reads no state
              const nn::Matrix<float> logits =
                  forward_sequences(greedy_in_, 1, 1, state->data(), {});
              *state = final_state();
              for (int i = 0; i < n; ++i) {
                const auto ui = uz(i);
                greedy_mask_.assign(uz(actions_[ui]), 1);
                env.action_mask(i, greedy_mask_);
                const std::span<const float> head{logits.col(i).data(), uz(actions_[ui])};
                joint[ui] = masked_argmax(head, greedy_mask_);
              }
            },
            [state] { state->setZero(); }};
  }
  void networks(const std::function<void(nn::Network<float>&, bool)>& each) override {
    for (int k = 0; k < agents_.num_networks(); ++k) each(agents_.net(k), k == 0);
  }
  // The agents share their one network: model.bin.
  void save(const std::filesystem::path& dir, nn::Optimizer<float>* optimizer) override {
    nn::save_network(dir / "model.bin", agents_.net(0), optimizer);
  }
  void load(const std::filesystem::path& dir) override { agents_.load(dir); }
  long long num_params() const override { return agents_.num_params(); }
  int outputs() const override { return agents_.outputs(); }
  std::string describe() const override {
    return agents_.net(0).describe() + ", shared by the agents";
  }

 private:
  AgentNetworks agents_;
  std::vector<int> actions_;
  std::vector<float> obs_;
  nn::Matrix<float> greedy_in_;  ///< the recurrent greedy policy's scratch
  std::vector<std::uint8_t> greedy_mask_;
};

// One network on the global state, the agents' heads side by side in its output.
class CentralizedActor final : public PolicyActor {
 public:
  CentralizedActor(const TeamLayout& layout, const std::vector<int>& actions,
                   const nn::NetworkDef& network, const nn::Shape& state)
      : layout_(layout), actions_(actions) {
    int total = 0;
    for (int a : actions_) {
      offsets_.push_back(total);
      total += a;
    }
    actor_ = std::make_unique<nn::Network<float>>(network, state, total);
    single_.resize(layout_.state_size, 1);
  }

  std::string name() const override { return "centralized"; }
  int columns() const override { return 1; }
  int input_size() const override { return layout_.state_size; }
  bool ratio_per_agent() const override { return false; }

  void encode(const Environment&, nn::ConstRef<float> state, nn::Matrix<float>& in,
              int k) override {
    in.col(k) = state;
  }
  nn::ConstRef<float> forward(const nn::Matrix<float>& in, int) override {
    return actor_->forward(in);
  }
  int state_size() const override { return actor_->state_size(); }
  nn::ConstRef<float> forward_sequences(const nn::Matrix<float>& in, int steps, int sequences,
                                        const float* initial,
                                        std::span<const std::uint8_t> resets) override {
    return actor_->forward_sequences(in.leftCols(steps), sequences, initial, resets);
  }
  nn::ConstRef<float> final_state() const override { return actor_->final_state(); }
  std::span<float> head(float* base, Eigen::Index rows, int k, int i) const override {
    return {base + static_cast<Eigen::Index>(k) * rows + offsets_[uz(i)], uz(actions_[uz(i)])};
  }
  void zero_grad() override { actor_->zero_grad(); }
  void learn(const nn::Matrix<float>& grad, int, nn::Optimizer<float>& optimizer) override {
    actor_->backward(grad);
    optimizer.step(actor_->params(), actor_->grads());
  }

  GreedyPolicy greedy_policy() override {
    // A recurrent actor's state (no rows for a feed-forward one), zero at each episode's start.
    auto state = std::make_shared<nn::Matrix<float>>(nn::Matrix<float>::Zero(state_size(), 1));
    return {[this, state](const Environment& env, std::span<int> joint) {
              env.state({single_.data(), uz(layout_.state_size)});
              const auto logits = actor_->forward_sequences(single_, 1, state->data());
              if (state->rows() > 0) *state = actor_->final_state();
              for (int i = 0; i < layout_.agents; ++i) {
                const auto ui = uz(i);
                mask_.assign(uz(actions_[ui]), 1);
                env.action_mask(i, mask_);
                std::vector<float> head(logits.data() + offsets_[ui],
                                        logits.data() + offsets_[ui] + actions_[ui]);
                joint[ui] = masked_argmax(head, mask_);
              }
            },
            [state] { state->setZero(); },
            /*reads_state=*/true};
  }
  void networks(const std::function<void(nn::Network<float>&, bool)>& each) override {
    each(*actor_, true);
  }
  void save(const std::filesystem::path& dir, nn::Optimizer<float>* optimizer) override {
    nn::save_network(dir / "model.bin", *actor_, optimizer);
  }
  void load(const std::filesystem::path& dir) override {
    nn::load_network(dir / "model.bin", *actor_);
  }
  long long num_params() const override { return actor_->num_params(); }
  int outputs() const override { return actor_->output_size(); }
  std::string describe() const override { return actor_->describe() + ", one head per agent"; }

 private:
  TeamLayout layout_;
  std::vector<int> actions_;
  std::vector<int> offsets_;  ///< each head's first logit
  std::unique_ptr<nn::Network<float>> actor_;
  nn::Matrix<float> single_;
  std::vector<std::uint8_t> mask_;
};

}  // namespace

std::unique_ptr<PolicyActor> make_policy_actor(bool decentralized, const TeamLayout& layout,
                                               const std::vector<int>& actions,
                                               const nn::NetworkDef& network,
                                               const nn::Shape& state) {
  if (decentralized) return std::make_unique<DecentralizedActor>(layout, actions, network);
  return std::make_unique<CentralizedActor>(layout, actions, network, state);
}

}  // namespace marl::team
