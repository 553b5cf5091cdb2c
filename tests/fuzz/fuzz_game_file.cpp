// Matrix game files (configs/games/): any text is a game or an InputError.
#include "core/error.hpp"
#include "envs/matrix_game.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)marl::envs::load_matrix_game(marl::fuzz::as_file(data, size, ".yaml"));
  } catch (const marl::InputError&) {
  }
  return 0;
}
