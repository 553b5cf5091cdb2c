add_library(marl_rl OBJECT
  baseline.cpp
  collector.cpp
  dqn.cpp
  drqn.cpp
  exact_policy_value.cpp
  factored_value_iteration.cpp
  features.cpp
  learner_parts.cpp
  nfq.cpp
  planner_curve.cpp
  q_network.cpp
  replay.cpp
  sequence_replay.cpp
  step_learner.cpp
  sum_tree.cpp
  tabular.cpp
  tbvi.cpp
  value_iteration.cpp)
target_link_libraries(marl_rl PUBLIC marl_core marl_nn PRIVATE marl_options)
