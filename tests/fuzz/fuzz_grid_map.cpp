// Grid map files (GridWorld and Rendezvous): any text is a map or an InputError.
#include "core/error.hpp"
#include "envs/grid_map.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)marl::envs::parse_grid_map(marl::fuzz::as_text(data, size), "fuzz.txt",
                                     {.several_starts = size % 2 == 1});
  } catch (const marl::InputError&) {
  }
  return 0;
}
