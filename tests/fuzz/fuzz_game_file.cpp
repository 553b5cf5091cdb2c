// Matrix game files (configs/games/): any text is a game or an InputError, and a game the loader
// accepts is played: every episode must end within the environment's step limit (a game whose
// stages formed a cycle once hung every learner and planner; tests/data/cyclic_game.yaml is in
// the seed corpus). The actions come from the input's bytes.
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "envs/matrix_game.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  marl::envs::MatrixGame game;
  try {
    game = marl::envs::load_matrix_game(marl::fuzz::as_file(data, size, ".yaml"));
  } catch (const marl::InputError&) {
    return 0;
  }
  const int repetitions = 1 + static_cast<int>(size % 3);
  if (static_cast<double>(repetitions) * static_cast<double>(game.stages.size()) > 1e6) return 0;
  marl::envs::MatrixGameEnv env(
      std::make_shared<const marl::envs::MatrixGameModel>(std::move(game), repetitions));
  const int limit = env.step_limit();
  if (limit <= 0) std::abort();
  marl::Rng rng(size);
  std::vector<int> action(static_cast<std::size_t>(env.num_agents()));
  std::vector<double> rewards(action.size());
  for (std::size_t episode = 0, at = 0; episode < 2; ++episode) {
    env.reset(rng);
    marl::StepStatus status;
    int steps = 0;
    do {
      for (std::size_t i = 0; i < action.size(); ++i, ++at) {
        action[i] = data[at % size] % env.num_actions(static_cast<int>(i));
      }
      status = env.step(action, rewards, rng);
      if (++steps > limit) std::abort();  // past the bound: the episode might never end
    } while (!status.terminated && !status.truncated);
  }
  return 0;
}
