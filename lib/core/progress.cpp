#include "core/progress.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace marl {

Progress::Progress(ProgressSettings settings, std::ostream* out, std::string what)
    : settings_(settings),
      out_(out),
      what_(std::move(what)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (!out_) settings_.mode = ProgressSettings::Mode::Off;
}

void Progress::update(long long done, long long total, double latest_eval) {
  if (settings_.mode == ProgressSettings::Mode::Off) return;
  const auto now = std::chrono::steady_clock::now();
  // The rate counts from the first unit of work, not from the set-up before it (a reference
  // solution can take longer than the run), which would make the first ETA hours long.
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  const double since = std::chrono::duration<double>(now - last_).count();
  const double interval = settings_.mode == ProgressSettings::Mode::Terminal
                              ? std::max(settings_.interval_s, 0.1)
                              : settings_.interval_s;
  if (since < interval && done < total) return;
  last_ = now;
  print(done, total, latest_eval);
}

void Progress::print(long long done, long long total, double latest_eval) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  char line[256];
  int n = std::snprintf(line, sizeof line, "%s %lld/%lld (%.1f%%) %.1f/s", what_.c_str(), done,
                        total, total > 0 ? 100.0 * static_cast<double>(done) / total : 0.0, rate);
  if (rate > 0 && done < total) {
    const auto eta = static_cast<long long>(static_cast<double>(total - done) / rate);
    n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n),
                       " ETA %lld:%02lld:%02lld", eta / 3600, eta / 60 % 60, eta % 60);
  }
  if (std::isfinite(latest_eval)) {
    std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), " eval %.4g", latest_eval);
  }
  if (settings_.mode == ProgressSettings::Mode::Terminal) {
    *out_ << "\r\033[K" << line << std::flush;
    printed_ = true;
  } else {
    *out_ << "progress: " << line << std::endl;
  }
}

void Progress::finish() {
  if (printed_ && settings_.mode == ProgressSettings::Mode::Terminal) {
    *out_ << "\r\033[K" << std::flush;
    printed_ = false;
  }
}

}  // namespace marl
