// Compiled for the baseline x86-64 processor whatever MARL_ARCH says (see lib/core/CMakeLists):
// the start-up check below runs before any other code of the program, so a binary built for a
// newer processor stops with one line instead of dying of an illegal instruction mid-sweep on an
// older cluster node.
#include "core/cpu.hpp"

#ifndef MARL_ARCH_NAME
#define MARL_ARCH_NAME "unknown"
#endif

#include <unistd.h>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

#include <cstdio>
#include <cstring>

namespace marl {
namespace {

struct Named {
  const char* name;
  bool CpuFeatures::*member;
};

constexpr Named kFeatures[] = {
    {"sse3", &CpuFeatures::sse3},         {"ssse3", &CpuFeatures::ssse3},
    {"sse4.1", &CpuFeatures::sse4_1},     {"sse4.2", &CpuFeatures::sse4_2},
    {"popcnt", &CpuFeatures::popcnt},     {"avx", &CpuFeatures::avx},
    {"avx2", &CpuFeatures::avx2},         {"fma", &CpuFeatures::fma},
    {"f16c", &CpuFeatures::f16c},         {"bmi", &CpuFeatures::bmi},
    {"bmi2", &CpuFeatures::bmi2},         {"avx512f", &CpuFeatures::avx512f},
    {"avx512dq", &CpuFeatures::avx512dq}, {"avx512cd", &CpuFeatures::avx512cd},
    {"avx512bw", &CpuFeatures::avx512bw}, {"avx512vl", &CpuFeatures::avx512vl},
};

}  // namespace

// No library templates on the start-up path: their inline instances are shared with the
// objects compiled for MARL_ARCH, and the linker keeps one of them, maybe one of those.
bool this_cpu_has(const char* f) {
#if defined(__x86_64__) || defined(__i386__)
  // __builtin_cpu_supports takes only string literals, hence the chain.
  __builtin_cpu_init();
  const auto is = [f](const char* name) { return std::strcmp(f, name) == 0; };
  if (is("sse3")) return __builtin_cpu_supports("sse3");
  if (is("ssse3")) return __builtin_cpu_supports("ssse3");
  if (is("sse4.1")) return __builtin_cpu_supports("sse4.1");
  if (is("sse4.2")) return __builtin_cpu_supports("sse4.2");
  if (is("popcnt")) return __builtin_cpu_supports("popcnt");
  if (is("avx")) return __builtin_cpu_supports("avx");
  if (is("avx2")) return __builtin_cpu_supports("avx2");
  if (is("fma")) return __builtin_cpu_supports("fma");
  if (is("f16c")) {
    // clang 14's __builtin_cpu_supports does not know f16c: CPUID leaf 1, ECX bit 29.
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    return __get_cpuid(1, &eax, &ebx, &ecx, &edx) && (ecx & (1u << 29)) != 0;
  }
  if (is("bmi")) return __builtin_cpu_supports("bmi");
  if (is("bmi2")) return __builtin_cpu_supports("bmi2");
  if (is("avx512f")) return __builtin_cpu_supports("avx512f");
  if (is("avx512dq")) return __builtin_cpu_supports("avx512dq");
  if (is("avx512cd")) return __builtin_cpu_supports("avx512cd");
  if (is("avx512bw")) return __builtin_cpu_supports("avx512bw");
  if (is("avx512vl")) return __builtin_cpu_supports("avx512vl");
#else
  (void)f;
#endif
  return false;
}

std::vector<std::string> missing_cpu_features(const CpuFeatures& built,
                                              bool (*cpu_has)(const char*)) {
  std::vector<std::string> missing;
  for (const Named& n : kFeatures) {
    if (built.*n.member && !cpu_has(n.name)) missing.emplace_back(n.name);
  }
  return missing;
}

std::string build_cpu_description() {
  std::string s(build_arch());
  std::string list;
  for (const Named& n : kFeatures) {
    if (!(build_cpu_features().*n.member)) continue;
    if (!list.empty()) list += ' ';
    list += n.name;
  }
  return list.empty() ? s : s + " (" + list + ")";
}

namespace {

// Priority 101 sorts this before every unprioritised static constructor of the program (the
// component registrations among them), which were compiled for MARL_ARCH.
__attribute__((constructor(101))) void refuse_a_processor_the_build_cannot_run_on() {
  const CpuFeatures& built = build_cpu_features();
  bool ok = true;
  for (const Named& n : kFeatures) ok = ok && (!(built.*n.member) || this_cpu_has(n.name));
  if (ok) return;
  std::fprintf(stderr, "marl-run: this binary was built for MARL_ARCH=%s, and this processor lacks",
               MARL_ARCH_NAME);
  for (const Named& n : kFeatures) {
    if (built.*n.member && !this_cpu_has(n.name)) std::fprintf(stderr, " %s", n.name);
  }
  std::fprintf(stderr,
               ": build it again on this machine, or configure with -DMARL_ARCH=x86-64 for a "
               "binary that runs on any x86-64 processor\n");
  std::fflush(stderr);
  _exit(2);
}

}  // namespace

}  // namespace marl
