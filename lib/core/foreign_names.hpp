#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace marl {

/// The "; did you mean ...?" of a message about an unknown key or section `key`, given the
/// nearest valid name by spelling (`guess`, maybe empty): a key another framework's configs use
/// (EPyMARL's `lr` and `t_max`, Stable-Baselines3's `n_steps`, MAPPO's `num_env_steps`, ...) is
/// answered with this project's dotted path and whose name it is, beside the spelling's guess
/// where that differs. Empty when there is neither.
std::string did_you_mean(std::string_view key, const std::string& guess);

/// Every dotted path the names of other frameworks point to (for the test that each still
/// names a key of this project).
std::vector<std::string> foreign_key_targets();

/// What an algorithm another framework offers (mappo, ippo, ppo, a2c, qplex, ...) is here, as a
/// clause for the message of an unknown algorithm, or empty.
std::string foreign_algorithm_hint(std::string_view type);

}  // namespace marl
