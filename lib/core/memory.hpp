#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/schema.hpp"

namespace marl {

/// How much memory a run may plan to use: `experiment.memory_limit`, or by default a share of the
/// machine's physical memory. Every large allocation (a compiled model, a replay buffer, a
/// network, a feature table) is estimated from the config and checked here before it is made, so
/// that a config that cannot fit is refused in a second with exit 2 instead of ending in
/// std::bad_alloc after minutes and gigabytes.
class MemoryBudget {
 public:
  /// The share of physical memory that the default limit allows.
  static constexpr double kDefaultShare = 0.8;

  /// A budget of `limit_gib` GiB set at `where`; 0 means kDefaultShare of physical memory.
  /// `checkpoints`: the run writes checkpoints, which hold a copy of its state while written.
  MemoryBudget(double limit_gib, SourceLocation where, bool checkpoints = false);

  /// The limit in bytes.
  double limit_bytes() const { return limit_; }

  /// Refuses `what`, estimated at `bytes`, with an InputError at `where` about `key_path` (the
  /// config key that sets its size): the message gives the estimate, the limit and `remedy` (what
  /// to change, "lower replay.capacity"), and names experiment.memory_limit. The estimates add up:
  /// `what` must fit beside everything required before it (a network, its target copy, the replay
  /// memory), and an accepted one is added to planned_bytes().
  void require(double bytes, const std::string& what, const SourceLocation& where,
               const std::string& key_path, const std::string& remedy) const;
  /// The same about `key` of the section `params`, with the remedy "lower <section>.<key>".
  void require(double bytes, const std::string& what, const Params& params,
               const std::string& key) const;
  /// Whether `bytes` fit beside what is planned.
  bool fits(double bytes) const { return planned_bytes() + bytes <= limit_; }
  /// Adds `bytes` to the plan without a check (what fits() accepted and is now allocated). The
  /// default budget outside a run plans nothing: a sum over unrelated objects would mean nothing.
  void plan(double bytes) const;
  /// What the run has planned so far: the sum of the accepted estimates (summary.json's
  /// memory.planned_bytes, beside the measured peak).
  double planned_bytes() const { return planned_.load(std::memory_order_relaxed); }
  /// Whether the run writes checkpoints (a replay memory is then held twice while one is written).
  bool checkpoints() const { return checkpoints_; }

  /// The budget of the run being built (set by the runner with ScopedMemoryBudget; otherwise the
  /// default). Components read it where they size their allocations; a global because every
  /// builder, through every registry, may need it.
  static const MemoryBudget& current();

 private:
  double limit_;
  // Added to as the builders make their requests (replicas may be built on worker threads).
  mutable std::atomic<double> planned_ = 0;
  bool checkpoints_ = false;
  std::string source_;  // how the limit was set, for the message
  SourceLocation where_;
};

/// Asks the kernel to back the untouched pages of [data, data + bytes) with transparent huge pages
/// (madvise MADV_HUGEPAGE, for the 2 MiB-aligned part; a no-op below 4 MiB, where the kernel
/// refuses, or elsewhere than Linux). For the large arrays filled once and swept many times (a
/// compiled model, Q tables): their first touch then faults a huge page at a time instead of
/// 4 KiB, and sweeps miss the TLB less. Values are unchanged; call it before writing the range.
void advise_huge_pages(const void* data, std::size_t bytes);

/// Reserves room for `n` elements in an empty `v` and advises huge pages for it.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

/// Makes `budget` the current one while it lives (the runner, around building and running).
class ScopedMemoryBudget {
 public:
  /// Installs `budget`; it must outlive this object.
  explicit ScopedMemoryBudget(const MemoryBudget& budget);
  /// A temporary would be gone before the budget is read.
  explicit ScopedMemoryBudget(MemoryBudget&&) = delete;
  ~ScopedMemoryBudget();
  ScopedMemoryBudget(const ScopedMemoryBudget&) = delete;
  ScopedMemoryBudget& operator=(const ScopedMemoryBudget&) = delete;

 private:
  const MemoryBudget* previous_;
};

/// The most resident memory this process has held so far (VmHWM), 0 if unknown.
std::size_t peak_resident_bytes();

/// The machine's physical memory in bytes (sysconf), 0 if unknown.
double physical_memory_bytes();

/// "1.5 GiB", "320 MiB", "12 KiB", "800 bytes".
std::string format_bytes(double bytes);

}  // namespace marl
