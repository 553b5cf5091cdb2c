#include "core/memory.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace marl {

namespace {
const MemoryBudget* g_current = nullptr;

const MemoryBudget& fallback_budget() {
  static const MemoryBudget fallback(0, {"the default memory limit", 0, 0});
  return fallback;
}
}  // namespace

std::size_t peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  // Advice only: a kernel without transparent huge pages says no, and nothing changes.
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<double>(pages) * static_cast<double>(page);
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char text[64];
  if (u == 0) {
    std::snprintf(text, sizeof text, "%.0f bytes", bytes);
  } else {
    std::snprintf(text, sizeof text, bytes < 10 ? "%.2f %s" : "%.1f %s", bytes, units[u]);
  }
  return text;
}

MemoryBudget::MemoryBudget(double limit_gib, SourceLocation where, bool checkpoints)
    : checkpoints_(checkpoints), where_(std::move(where)) {
  if (limit_gib > 0) {
    limit_ = limit_gib * 1024.0 * 1024.0 * 1024.0;
    source_ = "experiment.memory_limit";
  } else {
    const double physical = physical_memory_bytes();
    // Unknown physical memory: no limit rather than a wrong one.
    limit_ = physical > 0 ? kDefaultShare * physical : INFINITY;
    source_ = "the default experiment.memory_limit, " +
              std::to_string(static_cast<int>(kDefaultShare * 100)) + "% of this machine's " +
              format_bytes(physical);
  }
}

void MemoryBudget::require(double bytes, const std::string& what, const SourceLocation& where,
                           const std::string& key_path, const std::string& remedy) const {
  if (fits(bytes)) {
    plan(bytes);
    return;
  }
  // With a plan before it, both: this part's size says what to lower, the sum why it is refused.
  const double planned = planned_bytes();
  const std::string sum = format_bytes(planned + bytes);
  const std::string beside =
      sum != format_bytes(bytes) ? " (" + sum + " with the rest of the run)" : "";
  throw InputError(where, key_path,
                   what + " would need about " + format_bytes(bytes) + beside +
                       ", more than the memory limit of " + format_bytes(limit_) + " (" + source_ +
                       "); " + remedy + ", or raise experiment.memory_limit (GiB)");
}

void MemoryBudget::require(double bytes, const std::string& what, const Params& params,
                           const std::string& key) const {
  const auto* entry = params.find(key);
  const std::string path = params.section() + "." + key;
  require(bytes, what, entry ? entry->where : params.section_where(), path, "lower " + path);
}

void MemoryBudget::plan(double bytes) const {
  if (this != &fallback_budget()) planned_.fetch_add(bytes, std::memory_order_relaxed);
}

const MemoryBudget& MemoryBudget::current() {
  return g_current ? *g_current : fallback_budget();
}

ScopedMemoryBudget::ScopedMemoryBudget(const MemoryBudget& budget) : previous_(g_current) {
  g_current = &budget;
}

ScopedMemoryBudget::~ScopedMemoryBudget() {
  g_current = previous_;
}

}  // namespace marl
