#pragma once

#include <chrono>
#include <iosfwd>
#include <string>

namespace marl {

/// How a running job shows its progress: an updating line on a terminal; off a terminal (CI,
/// sweeps, Slurm jobs) a plain line every `interval_s` seconds with no control characters; or
/// nothing. Progress never touches the results (wall-clock time decides only what is printed).
struct ProgressSettings {
  /// Off; a redrawn line on a terminal; plain lines for logs.
  enum class Mode { Off, Terminal, Plain };
  Mode mode = Mode::Off;    ///< how progress is shown
  double interval_s = 5.0;  ///< Plain: seconds between lines; Terminal: between redraws (min 0.1)
  std::string label;        ///< what runs, e.g. the algorithm's name
};

/// The progress line of a run, redrawn at most a few times a second.
class Progress {
 public:
  /// Progress of `what` written to `out` (nothing when out is nullptr).
  Progress(ProgressSettings settings, std::ostream* out, std::string what);

  /// `done` of `total` units (iterations, trajectories, steps); the latest evaluation return, or
  /// NaN when there is none yet. Cheap when nothing is due to be printed.
  void update(long long done, long long total, double latest_eval);
  /// Ends an updating line.
  void finish();

 private:
  void print(long long done, long long total, double latest_eval);

  ProgressSettings settings_;
  std::ostream* out_;
  std::string what_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
  bool started_ = false;  ///< whether update has been called (start_ is then its first call)
};

}  // namespace marl
