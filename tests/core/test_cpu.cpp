// The start-up processor check: what a build needs against what a processor has.
#include "core/cpu.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace marl {
namespace {

bool old_processor(const char* f) {
  // SSE4.2-era: no AVX at all.
  for (const char* has : {"sse3", "ssse3", "sse4.1", "sse4.2", "popcnt"}) {
    if (std::strcmp(f, has) == 0) return true;
  }
  return false;
}

TEST(Cpu, ABuildForNewerExtensionsNamesWhatTheProcessorLacks) {
  CpuFeatures built;
  built.sse4_2 = true;
  built.avx2 = true;
  built.fma = true;
  built.avx512f = true;
  EXPECT_EQ(missing_cpu_features(built, old_processor),
            (std::vector<std::string>{"avx2", "fma", "avx512f"}));
  EXPECT_TRUE(missing_cpu_features(CpuFeatures{}, old_processor).empty())
      << "a portable build runs anywhere";
}

TEST(Cpu, ThisBinaryRunsHereAndSaysWhatItWasBuiltFor) {
  // The binary got past the start-up check, so this processor has all it was built for.
  EXPECT_TRUE(missing_cpu_features(build_cpu_features(), this_cpu_has).empty());
  const std::string d = build_cpu_description();
  EXPECT_EQ(d.rfind(std::string(build_arch()), 0), 0u) << d;
#if defined(__AVX2__)
  EXPECT_NE(d.find("avx2"), std::string::npos) << d;
  EXPECT_TRUE(this_cpu_has("avx2"));
#endif
  EXPECT_FALSE(this_cpu_has("no-such-extension"));
}

}  // namespace
}  // namespace marl
