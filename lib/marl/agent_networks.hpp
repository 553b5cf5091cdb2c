#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "marl/decentralized_policy.hpp"
#include "marl/team_replay.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"

namespace marl::team {

/// The per-agent utility networks of a value-decomposed team: Q_i(o_i, .) over agent i's own
/// actions, from its own observation only. With shared parameters one network serves every
/// agent and its input ends in the one-hot of the agent's id (the EPyMARL convention), so agents
/// can still act differently; otherwise each agent has its own network. Outputs are
/// max_actions wide; an agent with fewer actions never reads past its own (its mask is 0 there).
/// When every observation is the same C x H x W image, the networks take it as an image (their
/// conv layers convolve it) and the shared network's one-hot id becomes `agents` more planes,
/// plane C + i all ones for agent i.
///
/// As a DecentralizedPolicy it is the greedy policy: argmax over the valid actions.
class AgentNetworks final : public DecentralizedPolicy {
 public:
  AgentNetworks(const TeamLayout& layout, std::vector<int> actions, const nn::NetworkDef& spec,
                bool share_parameters);

  int agents() const { return layout_.agents; }
  int input_size() const { return input_size_; }
  const nn::Shape& input_shape() const { return input_shape_; }
  int outputs() const { return layout_.max_actions; }
  bool shared() const { return shared_; }
  int num_networks() const { return static_cast<int>(nets_.size()); }
  nn::Network<float>& net(int k) { return *nets_[static_cast<std::size_t>(k)]; }
  const nn::Network<float>& net(int k) const { return *nets_[static_cast<std::size_t>(k)]; }
  long long num_params() const;

  /// Agent `agent`'s input column: its observation (zero-padded to the largest) and, with shared
  /// parameters, its one-hot id.
  void encode(int agent, std::span<const float> observation, std::span<float> input) const;
  /// Q for `inputs` holding `batch` columns per agent, agent-major (agent i's at i * batch);
  /// the result has the same layout and stays valid until the next forward().
  const nn::Matrix<float>& forward(const nn::Matrix<float>& inputs, int batch);
  /// The networks' own input buffers for `batch` columns per agent (forward()'s layout):
  /// write agent i's column k at input(i, k), then forward_inputs() runs them without copying
  /// them. A later prepare_inputs() of more columns may move the buffers.
  void prepare_inputs(int batch);
  std::span<float> input(int agent, int k);
  const nn::Matrix<float>& forward_inputs();
  /// forward() of `other`'s prepared inputs (the target networks on the online ones').
  const nn::Matrix<float>& forward_inputs_of(const AgentNetworks& other);
  /// Adds the parameter gradients of dL/dQ = `grad` (forward()'s layout) for the latest forward.
  void backward(const nn::Matrix<float>& grad, int batch);
  void zero_grad();

  void initialize(Rng& rng);
  void copy_params_from(const AgentNetworks& other);
  void soft_update_from(const AgentNetworks& other, float tau);

  /// The greedy action (DecentralizedPolicy).
  int act(int agent, std::span<const float> observation, std::span<const std::uint8_t> mask,
          Rng& rng) override;
  /// One agent's observation and valid actions, for act_all().
  struct Query {
    int agent;
    std::span<const float> observation;
    std::span<const std::uint8_t> mask;
  };
  /// The greedy action of every query, in one forward per network (a team's decision, over
  /// every environment copy): the actions act() gives one at a time, the same bytes.
  void act_all(std::span<const Query> queries, std::span<int> actions);

  /// model.bin (shared) or model_agent<i>.bin (one per agent) in `dir`, with the optimizers.
  void save(const std::filesystem::path& dir,
            std::vector<std::unique_ptr<nn::Optimizer<float>>>& optimizers) const;
  /// Loads what save() wrote (InputError for a missing or mismatched file).
  void load(const std::filesystem::path& dir);

 private:
  std::filesystem::path file(const std::filesystem::path& dir, int k) const;

  TeamLayout layout_;
  std::vector<int> actions_;
  bool shared_;
  nn::Shape input_shape_;
  int input_size_;
  std::vector<std::unique_ptr<nn::Network<float>>> nets_;
  nn::Matrix<float> out_, single_, block_, queries_;
  std::vector<std::size_t> asked_;   ///< act_all(): the queries of one network
  int prepared_ = 0;                 ///< prepare_inputs()'s columns per agent
  std::vector<float*> prepared_at_;  ///< each network's input buffer, from prepare_inputs()
  /// out_ = every network's forward of input_of(k, columns) over `batch` columns per agent
  /// (network k's columns), agent-major.
  template <class InputOf>
  const nn::Matrix<float>& forward_each(int batch, InputOf&& input_of);
};

}  // namespace marl::team
