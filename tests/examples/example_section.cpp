// docs/design.md, "How to add a config section": a module's section is a Fields table and one
// registration; components read it through the SectionValues they are built with.
#include "examples/example_section.hpp"

#include "core/sections.hpp"

namespace marl::examples {

using namespace marl::rl;

const Fields<EpsilonSchedule>& exploration_fields() {
  static const Fields<EpsilonSchedule> fields = [] {
    Fields<EpsilonSchedule> f;
    f.add("start", &EpsilonSchedule::start, "exploration at the first step").in_range(0, 1);
    f.add("end", &EpsilonSchedule::end, "exploration after the decay").in_range(0, 1);
    f.add("decay_steps", &EpsilonSchedule::decay_steps, "steps from start to end")
        .in_range(0, 1e10);
    f.choice("schedule", &EpsilonSchedule::exponential, {{"linear", false}, {"exponential", true}},
             "shape of the decay");
    return f;
  }();
  return fields;
}

const EpsilonSchedule& exploration_section(const SectionValues& sections) {
  return sections.get<EpsilonSchedule>("example_exploration");
}

namespace {
[[maybe_unused]] const bool registered = SectionRegistry::global().add(
    table_section("example_exploration", "an exploration schedule (the how-to example)",
                  "example_exploration (for the example learner)", exploration_fields()));
}  // namespace

}  // namespace marl::examples
