#include "marl/agent_networks.hpp"

#include <algorithm>
#include <stdexcept>

#include "nn/serialization.hpp"

namespace marl::team {

namespace {

nn::Shape input_shape_of(const TeamLayout& layout, bool shared) {
  const int ids = shared ? layout.agents : 0;
  const std::vector<int>& image = layout.observation_image;
  if (image.size() == 3) return {image[0] + ids, image[1], image[2]};
  return {layout.observation_size + ids, 1, 1};
}

}  // namespace

AgentNetworks::AgentNetworks(const TeamLayout& layout, std::vector<int> actions,
                             const nn::NetworkDef& spec, bool share_parameters)
    : layout_(layout),
      actions_(std::move(actions)),
      shared_(share_parameters),
      input_shape_(input_shape_of(layout, share_parameters)),
      input_size_(input_shape_.size()) {
  const int count = shared_ ? 1 : layout_.agents;
  for (int k = 0; k < count; ++k) {
    nets_.push_back(std::make_unique<nn::Network<float>>(spec, input_shape_, layout_.max_actions));
  }
  single_.resize(input_size_, 1);
}

long long AgentNetworks::num_params() const {
  long long total = 0;
  for (const auto& n : nets_) total += n->num_params();
  return total;
}

void AgentNetworks::encode(int agent, std::span<const float> observation,
                           std::span<float> input) const {
  std::fill(input.begin(), input.end(), 0.0f);
  std::copy(observation.begin(), observation.end(), input.begin());
  if (!shared_) return;
  if (layout_.observation_image.empty()) {
    input[static_cast<std::size_t>(layout_.observation_size + agent)] = 1.0f;
    return;
  }
  const auto plane = static_cast<std::size_t>(input_shape_.height * input_shape_.width);
  const auto first =
      static_cast<std::size_t>(layout_.observation_size) + static_cast<std::size_t>(agent) * plane;
  std::fill(input.begin() + static_cast<std::ptrdiff_t>(first),
            input.begin() + static_cast<std::ptrdiff_t>(first + plane), 1.0f);
}

template <class InputOf>
const nn::Matrix<float>& AgentNetworks::forward_each(int batch, InputOf&& input_of) {
  out_.resize(outputs(), static_cast<Eigen::Index>(agents()) * batch);
  if (shared_) {
    out_ = nets_[0]->forward(input_of(0, static_cast<Eigen::Index>(agents()) * batch));
    return out_;
  }
  for (int i = 0; i < agents(); ++i) {
    out_.middleCols(i * batch, batch) =
        nets_[static_cast<std::size_t>(i)]->forward(input_of(i, batch));
  }
  return out_;
}

const nn::Matrix<float>& AgentNetworks::forward(const nn::Matrix<float>& inputs, int batch) {
  out_.resize(outputs(), inputs.cols());
  if (shared_) {
    out_ = nets_[0]->forward(inputs);
  } else {
    for (int i = 0; i < agents(); ++i) {
      out_.middleCols(i * batch, batch) =
          nets_[static_cast<std::size_t>(i)]->forward(inputs.middleCols(i * batch, batch));
    }
  }
  return out_;
}

void AgentNetworks::prepare_inputs(int batch) {
  prepared_ = batch;
  prepared_at_.clear();
  for (auto& n : nets_) {
    prepared_at_.push_back(
        n->input_buffer(shared_ ? static_cast<Eigen::Index>(agents()) * batch : batch).data());
  }
}

std::span<float> AgentNetworks::input(int agent, int k) {
  const auto d = static_cast<std::size_t>(input_size_);
  const int net = shared_ ? 0 : agent, col = shared_ ? agent * prepared_ + k : k;
  return {prepared_at_[static_cast<std::size_t>(net)] + static_cast<std::size_t>(col) * d, d};
}

// A network's forward of its own input buffer copies nothing (Network::input_buffer).
const nn::Matrix<float>& AgentNetworks::forward_inputs() {
  return forward_each(prepared_, [&](int k, Eigen::Index cols) {
    return nn::ConstRef<float>(nets_[static_cast<std::size_t>(k)]->input_buffer(cols));
  });
}

const nn::Matrix<float>& AgentNetworks::forward_inputs_of(const AgentNetworks& other) {
  return forward_each(other.prepared_, [&](int k, Eigen::Index cols) {
    return other.nets_[static_cast<std::size_t>(k)]->buffered_input(cols);
  });
}

void AgentNetworks::backward(const nn::Matrix<float>& grad, int batch) {
  if (shared_) {
    nets_[0]->backward(grad);
    return;
  }
  for (int i = 0; i < agents(); ++i) {
    // The network's own forward of this block is still its latest: each agent's net ran once.
    block_ = grad.middleCols(i * batch, batch);
    nets_[static_cast<std::size_t>(i)]->backward(block_);
  }
}

void AgentNetworks::zero_grad() {
  for (auto& n : nets_) n->zero_grad();
}

void AgentNetworks::initialize(Rng& rng) {
  for (auto& n : nets_) n->initialize(rng);
}

void AgentNetworks::copy_params_from(const AgentNetworks& other) {
  for (std::size_t k = 0; k < nets_.size(); ++k) nets_[k]->copy_params_from(*other.nets_[k]);
}

void AgentNetworks::soft_update_from(const AgentNetworks& other, float tau) {
  for (std::size_t k = 0; k < nets_.size(); ++k) nets_[k]->soft_update_from(*other.nets_[k], tau);
}

int AgentNetworks::act(int agent, std::span<const float> observation,
                       std::span<const std::uint8_t> mask, Rng&) {
  encode(agent, observation, {single_.data(), static_cast<std::size_t>(input_size_)});
  const auto q = nets_[shared_ ? 0 : static_cast<std::size_t>(agent)]->forward(single_);
  const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(agent)]);
  return masked_argmax({q.data(), own}, mask.first(own));
}

void AgentNetworks::act_all(std::span<const Query> queries, std::span<int> actions) {
  const auto din = static_cast<std::size_t>(input_size_);
  for (int k = 0; k < num_networks(); ++k) {
    asked_.clear();
    for (std::size_t q = 0; q < queries.size(); ++q) {
      if (shared_ || queries[q].agent == k) asked_.push_back(q);
    }
    if (asked_.empty()) continue;
    // Kept at the largest count so far: how many act greedily changes from decision to decision.
    const auto count = static_cast<Eigen::Index>(asked_.size());
    if (queries_.cols() < count) queries_.resize(input_size_, count);
    for (std::size_t c = 0; c < asked_.size(); ++c) {
      const Query& query = queries[asked_[c]];
      encode(query.agent, query.observation,
             {queries_.col(static_cast<Eigen::Index>(c)).data(), din});
    }
    const auto q = nets_[static_cast<std::size_t>(k)]->forward(queries_.leftCols(count));
    for (std::size_t c = 0; c < asked_.size(); ++c) {
      const Query& query = queries[asked_[c]];
      const auto own = static_cast<std::size_t>(actions_[static_cast<std::size_t>(query.agent)]);
      actions[asked_[c]] =
          masked_argmax({q.col(static_cast<Eigen::Index>(c)).data(), own}, query.mask.first(own));
    }
  }
}

std::filesystem::path AgentNetworks::file(const std::filesystem::path& dir, int k) const {
  return dir / (shared_ ? std::string("model.bin") : "model_agent" + std::to_string(k) + ".bin");
}

void AgentNetworks::save(const std::filesystem::path& dir,
                         std::vector<std::unique_ptr<nn::Optimizer<float>>>& optimizers) const {
  for (int k = 0; k < num_networks(); ++k) {
    nn::save_network(file(dir, k), net(k), optimizers[static_cast<std::size_t>(k)].get());
  }
}

void AgentNetworks::load(const std::filesystem::path& dir) {
  for (int k = 0; k < num_networks(); ++k) nn::load_network(file(dir, k), net(k));
}

}  // namespace marl::team
