// The contract every registered mixer keeps with the team learner: PopArt's rescaling
// (Mixer::rescale_values) turns each value the mixer gives, and Weighted QMIX's Q*^, into
// scale * value + shift, and leaves every agent's greedy action as it was (the how-to example,
// tests/examples/example_mixer.cpp, as well).
#include "marl/mixer.hpp"

#include <gtest/gtest.h>

#include "marl/central_value.hpp"
#include "nn/topology.hpp"

namespace marl::team {
namespace {

constexpr int kAgents = 3, kActions = 4, kObservation = 5, kState = 6, kBatch = 7;

struct Team {
  std::vector<std::unique_ptr<nn::Network<float>>> utilities;
  nn::Matrix<float> observations, states;  // observation x (agent-major batch), state x batch

  explicit Team(bool shared) {
    const nn::NetworkDef def = nn::parse_network_def("{layers: [{dense: 8, activation: relu}]}");
    Rng rng(11);
    for (int k = 0; k < (shared ? 1 : kAgents); ++k) {
      utilities.push_back(
          std::make_unique<nn::Network<float>>(def, nn::Shape{kObservation, 1, 1}, kActions));
      utilities.back()->initialize(rng);
    }
    observations = nn::Matrix<float>::Random(kObservation, kAgents * kBatch);
    states = nn::Matrix<float>::Random(kState, kBatch);
  }
  // Every agent's utilities of every action (actions x agent-major batch).
  nn::Matrix<float> all() {
    nn::Matrix<float> q(kActions, kAgents * kBatch);
    for (int i = 0; i < kAgents; ++i) {
      nn::Network<float>& net = *utilities[utilities.size() == 1 ? 0 : i];
      q.middleCols(i * kBatch, kBatch) = net.forward(observations.middleCols(i * kBatch, kBatch));
    }
    return q;
  }
  // The utilities of action (i + k) mod |A| of agent i in column k (agents x batch).
  static nn::Matrix<float> chosen(const nn::Matrix<float>& q) {
    nn::Matrix<float> out(kAgents, kBatch);
    for (int i = 0; i < kAgents; ++i) {
      for (int k = 0; k < kBatch; ++k) out(i, k) = q((i + k) % kActions, i * kBatch + k);
    }
    return out;
  }
  std::vector<nn::Network<float>*> pointers() {
    std::vector<nn::Network<float>*> p;
    for (auto& net : utilities) p.push_back(net.get());
    return p;
  }
};

std::vector<Eigen::Index> greedy(const nn::Matrix<float>& q) {
  std::vector<Eigen::Index> best(static_cast<std::size_t>(q.cols()));
  for (Eigen::Index c = 0; c < q.cols(); ++c) q.col(c).maxCoeff(&best[static_cast<std::size_t>(c)]);
  return best;
}

TEST(Mixer, RescaledValuesAreTheAffineMapOfTheValuesBeforeAndTheGreedyActionsStay) {
  TeamLayout layout;
  layout.agents = kAgents;
  layout.observation_size = kObservation;
  layout.state_size = kState;
  layout.max_actions = kActions;
  std::vector<int> joint(static_cast<std::size_t>(kAgents * kBatch));
  for (std::size_t c = 0; c < joint.size(); ++c) joint[c] = static_cast<int>(c % kActions);
  const float scale = 0.37f, shift = -2.25f;
  for (const char* name : {"iql", "vdn", "qmix", "cw_qmix", "ow_qmix", "example_weighted_vdn"}) {
    for (bool shared : {true, false}) {
      SCOPED_TRACE(std::string(name) + (shared ? ", shared utilities" : ", one per agent"));
      Team team(shared);
      std::unique_ptr<Mixer> mixer = mixer_spec(name).make(layout);
      Rng rng(5);
      mixer->initialize(rng);
      const nn::Matrix<float> q_before = team.all();
      const nn::Matrix<float> before = mixer->forward(Team::chosen(q_before), team.states);
      nn::Matrix<float> central_before;
      if (mixer->central()) central_before = mixer->central()->forward(team.states, joint);

      mixer->rescale_values(scale, shift, team.pointers());
      const nn::Matrix<float> q_after = team.all();
      const nn::Matrix<float> after = mixer->forward(Team::chosen(q_after), team.states);
      ASSERT_EQ(after.cols(), before.cols());
      for (Eigen::Index c = 0; c < before.cols(); ++c) {
        EXPECT_NEAR(after(0, c), scale * before(0, c) + shift, 1e-5f * (1 + std::abs(before(0, c))))
            << "value " << c;
      }
      EXPECT_EQ(greedy(q_after), greedy(q_before));
      if (mixer->central()) {
        const nn::Matrix<float> central_after = mixer->central()->forward(team.states, joint);
        for (Eigen::Index c = 0; c < kBatch; ++c) {
          EXPECT_NEAR(central_after(0, c), scale * central_before(0, c) + shift,
                      1e-5f * (1 + std::abs(central_before(0, c))));
        }
      }
    }
  }
}

}  // namespace
}  // namespace marl::team
