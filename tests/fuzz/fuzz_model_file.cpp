// model.bin: any bytes load into the network they were saved for or are an InputError, and a
// refused file leaves the network as it was. The input is the file without its checksum: the
// harness appends the right one, so that mutations reach the parser behind it (a file with a
// wrong checksum is refused at once, and a test covers that).
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/results.hpp"
#include "core/rng.hpp"
#include "fuzz_support.hpp"
#include "nn/optimizer.hpp"
#include "nn/serialization.hpp"
#include "nn/topology.hpp"

namespace {

using namespace marl::nn;

struct Target {
  Network<float> net{parse_network_def("{layers: [{dense: 8, activation: relu}]}"), Shape{3, 1, 1},
                     2};
  Optimizer<float> optimizer{OptimizerDef{}, net.num_params()};
  Vector<float> initial;

  Target() {
    marl::Rng rng(1);
    net.initialize(rng);
    initial = net.params();
  }
};

Target& target() {
  static Target t;
  return t;
}

}  // namespace

// With MARL_FUZZ_SEED set, writes a valid input there (a saved model, checksum cut) and exits:
// scripts/fuzz.sh makes the seed corpus so.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("MARL_FUZZ_SEED")) {
    const std::string file = std::string(out) + ".full";
    save_network(file, target().net, &target().optimizer);
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(out, std::ios::binary) << bytes.substr(0, bytes.size() - 8);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Target& t = target();
  std::string bytes(marl::fuzz::as_text(data, size));
  const std::uint64_t checksum = marl::fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  const auto path = marl::fuzz::as_file(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                        bytes.size(), ".bin");
  try {
    load_network(path, t.net, &t.optimizer);
    if (!t.net.params().allFinite()) throw std::logic_error("a non-finite weight was loaded");
  } catch (const marl::InputError&) {
    if (t.net.params() != t.initial) throw std::logic_error("a refused file changed the network");
  }
  t.net.params() = t.initial;
  return 0;
}
