add_library(marl_team OBJECT
  agent_networks.cpp
  central_value.cpp
  decentralized_policy.cpp
  mixers/independent.cpp
  mixers/qmix.cpp
  mixers/vdn.cpp
  mixers/weighted_qmix.cpp
  policy_actor.cpp
  policy_gradient.cpp
  policy_heads.cpp
  qmix_mixer.cpp
  recurrent_team_q_learner.cpp
  team_q_learner.cpp
  team_replay.cpp)
target_link_libraries(marl_team PUBLIC marl_core marl_nn marl_rl PRIVATE marl_options)
