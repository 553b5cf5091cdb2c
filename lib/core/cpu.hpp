#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace marl {

/// The instruction-set extensions a build's code may use (those its compiler was allowed, from
/// MARL_ARCH at configure time); all false on a portable x86-64 build and on other processors.
struct CpuFeatures {
  bool sse3 = false;      ///< SSE3
  bool ssse3 = false;     ///< SSSE3
  bool sse4_1 = false;    ///< SSE4.1
  bool sse4_2 = false;    ///< SSE4.2
  bool popcnt = false;    ///< POPCNT
  bool avx = false;       ///< AVX (256-bit vectors)
  bool avx2 = false;      ///< AVX2
  bool fma = false;       ///< fused multiply-add (FMA3)
  bool f16c = false;      ///< half-precision conversions
  bool bmi = false;       ///< BMI1
  bool bmi2 = false;      ///< BMI2
  bool avx512f = false;   ///< AVX-512 foundation (512-bit vectors)
  bool avx512dq = false;  ///< AVX-512 DQ
  bool avx512cd = false;  ///< AVX-512 CD
  bool avx512bw = false;  ///< AVX-512 BW
  bool avx512vl = false;  ///< AVX-512 VL
};

/// What this binary was compiled for.
const CpuFeatures& build_cpu_features();
/// The MARL_ARCH the binary was configured with ("native", "x86-64", "x86-64-v3", ...).
std::string_view build_arch();
/// "native (avx2 fma avx512f ...)": the configured architecture and the extensions it implies,
/// as `--version` and summary.json report it.
std::string build_cpu_description();

/// The extensions in `built` that `cpu_has` (asked by name: "avx2", "fma", ...) denies, in
/// the order of CpuFeatures. Empty when the binary can run.
std::vector<std::string> missing_cpu_features(const CpuFeatures& built,
                                              bool (*cpu_has)(const char*));
/// Whether this processor has the named extension (`__builtin_cpu_supports`; false off x86).
bool this_cpu_has(const char* feature);

}  // namespace marl
