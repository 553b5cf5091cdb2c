// Prints the report's Figure 3: the number of BlocksWorld states against the number of blocks.
// The report variant's count is the closed form (2n - 1)! / (n - 1)! that its perfect index
// ranks into; the RLPy variant's is the formula and, independently, the size of the state table
// its model enumerates. (The tests also check both against brute-force enumeration.)
#include <cstdio>

#include "envs/blocksworld.hpp"

int main() {
  using marl::envs::BlocksWorldDef;
  std::printf("%6s %16s %16s %20s\n", "blocks", "report |S|", "rlpy |S|", "rlpy (enumerated)");
  for (int n = 1; n <= 8; ++n) {
    BlocksWorldDef def;
    def.blocks = n;
    def.variant = BlocksWorldDef::Variant::Rlpy;
    const int enumerated = marl::envs::BlocksWorldModel(def).num_states();
    std::printf("%6d %16llu %16llu %20d\n", n,
                static_cast<unsigned long long>(
                    marl::envs::blocksworld_state_count(BlocksWorldDef::Variant::Report, n)),
                static_cast<unsigned long long>(
                    marl::envs::blocksworld_state_count(BlocksWorldDef::Variant::Rlpy, n)),
                enumerated);
  }
  return 0;
}
