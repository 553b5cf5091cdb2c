// Vehicle files (configs/vehicles.yaml): any text is a set of flyable vehicles or an InputError.
#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "sim/vehicle_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)marl::sim::load_vehicle_file(marl::fuzz::as_file(data, size, ".yaml"));
  } catch (const marl::InputError&) {
  }
  return 0;
}
