#pragma once

#include "core/fields.hpp"
#include "rl/learner_parts.hpp"

namespace marl {
class SectionValues;
}  // namespace marl

namespace marl::examples {

// The `example_exploration:` section: an epsilon schedule any learner can read.
const Fields<rl::EpsilonSchedule>& exploration_fields();
// The section of a config (its defaults when absent); marks it used.
const rl::EpsilonSchedule& exploration_section(const SectionValues& sections);

}  // namespace marl::examples
