// Grid map files (GridWorld and Rendezvous): any text is a map or an InputError, and a map the
// parser accepts is played as a GridWorld (unless the model refuses it, as a map without a start):
// every episode must end within the step limit. The moves come from the input's bytes.
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "core/error.hpp"
#include "envs/grid_map.hpp"
#include "envs/gridworld.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  marl::envs::GridMap map;
  try {
    map = marl::envs::parse_grid_map(marl::fuzz::as_text(data, size), "fuzz.txt",
                                     {.several_starts = size % 2 == 1});
  } catch (const marl::InputError&) {
    return 0;
  }
  std::shared_ptr<const marl::envs::GridWorldModel> model;
  try {
    marl::envs::GridWorldDef def;
    def.max_steps = 50;
    def.random_start = size % 4 >= 2;
    model = std::make_shared<const marl::envs::GridWorldModel>(std::move(map), def);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  marl::envs::GridWorld env(model);
  const int limit = env.step_limit();
  if (limit <= 0) std::abort();
  marl::Rng rng(size);
  double reward = 0;
  for (std::size_t episode = 0, at = 0; episode < 2; ++episode) {
    env.reset(rng);
    marl::StepStatus status;
    int steps = 0;
    do {
      const int action = data[at++ % size] % env.num_actions(0);
      status = env.step({&action, 1}, {&reward, 1}, rng);
      if (++steps > limit) std::abort();
    } while (!status.terminated && !status.truncated);
  }
  return 0;
}
