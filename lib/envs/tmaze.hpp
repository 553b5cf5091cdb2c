#pragma once

#include "core/environment.hpp"

namespace marl::envs {

/// The T-maze of Bakker (2002), a memory task: a corridor of `length` cells ends at a junction
/// with an arm up and an arm down. At the start, cell 0, the observation shows a cue (up or
/// down, drawn uniformly at each reset); along the corridor it shows only "corridor", at the
/// junction only "junction". Actions: 0 forward, 1 up, 2 down. Forward moves one cell (at the
/// junction it bumps: -0.1); up or down in the corridor bumps (-0.1) and stays; at the junction
/// they end the episode, +1 for the arm the cue named and -1 for the other. Truncated after
/// `max_steps`. The optimal return is 1 (the discounted one gamma^length, from length forward
/// steps and the right turn); a policy of the current observation can only guess at the
/// junction, worth 0 on average, and so can any policy of the last k observations for
/// k <= length. The observation is [cue up, cue down, corridor, junction]; the global state,
/// [position / length, cue up, cue down], is the whole truth.
class TMaze final : public Environment {
 public:
  TMaze(int length, int max_steps);

  int length() const { return length_; }
  int position() const { return position_; }
  int cue() const { return cue_; }  ///< 1: up, 2: down (the action that pays)

  int num_agents() const override { return 1; }
  int step_limit() const override { return max_steps_; }
  int num_actions(int) const override { return 3; }
  std::vector<int> observation_shape(int) const override { return {4}; }
  std::vector<int> state_shape() const override { return {3}; }
  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  void observe(int agent, std::span<float> out) const override;
  void state(std::span<float> out) const override;

 private:
  int length_, max_steps_;
  int position_ = 0, cue_ = 1, steps_ = 0;
  bool done_ = true;
};

}  // namespace marl::envs
