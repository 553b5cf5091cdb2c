#pragma once

#include <memory>

#include "marl/team_q_learner.hpp"

namespace marl::team {

/// The team Q-learners (iql, vdn, qmix) with recurrent agents, as PyMARL trains them: the
/// shared utility network holds a gru, so each agent's utilities depend on its own history of
/// observations, not just the latest. Acting carries every agent's state of every copy from
/// step to step (zero at each episode's start), exploring or not; the replay keeps each copy's
/// team steps in order (rl::SequenceReplay) and an update trains chunks of them
/// (sequence_length, burn_in; 0 trains whole episodes up to the environment's step limit) by
/// backpropagation through time. The chunk's steps are mixed as any batch of transitions is
/// (the mixer sees each step's utilities and global state), and each trained value's target is
/// its n-step or lambda-return within the chunk from the target mixer's value of the state
/// after (rl::SequenceTargets). Built by the team learners' build function when the network has
/// a gru; Weighted QMIX, prioritized replay, the pipeline and per-agent networks are refused.
std::unique_ptr<Algorithm> make_recurrent_team_q_learner(const Environment& env, TeamQDef def,
                                                         const Params& p,
                                                         const SectionValues& sections);

}  // namespace marl::team
