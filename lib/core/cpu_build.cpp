// Compiled with the build's architecture flags: the macros below say what the compiler was
// allowed to use. Only constant data lives here, so nothing in this file executes an instruction
// the processor may lack before the start-up check in cpu.cpp has run.
#include "core/cpu.hpp"

#ifndef MARL_ARCH_NAME
#define MARL_ARCH_NAME "unknown"
#endif

namespace marl {
namespace {
constexpr CpuFeatures kBuilt = [] {
  CpuFeatures f;
#ifdef __SSE3__
  f.sse3 = true;
#endif
#ifdef __SSSE3__
  f.ssse3 = true;
#endif
#ifdef __SSE4_1__
  f.sse4_1 = true;
#endif
#ifdef __SSE4_2__
  f.sse4_2 = true;
#endif
#ifdef __POPCNT__
  f.popcnt = true;
#endif
#ifdef __AVX__
  f.avx = true;
#endif
#ifdef __AVX2__
  f.avx2 = true;
#endif
#ifdef __FMA__
  f.fma = true;
#endif
#ifdef __F16C__
  f.f16c = true;
#endif
#ifdef __BMI__
  f.bmi = true;
#endif
#ifdef __BMI2__
  f.bmi2 = true;
#endif
#ifdef __AVX512F__
  f.avx512f = true;
#endif
#ifdef __AVX512DQ__
  f.avx512dq = true;
#endif
#ifdef __AVX512CD__
  f.avx512cd = true;
#endif
#ifdef __AVX512BW__
  f.avx512bw = true;
#endif
#ifdef __AVX512VL__
  f.avx512vl = true;
#endif
  return f;
}();
}  // namespace

const CpuFeatures& build_cpu_features() {
  return kBuilt;
}

std::string_view build_arch() {
  return MARL_ARCH_NAME;
}

}  // namespace marl
