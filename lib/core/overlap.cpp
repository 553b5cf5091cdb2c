#include "core/overlap.hpp"

#include <exception>

namespace marl {

Overlap::Overlap(int threads) {
  if (threads >= 2) worker_ = std::thread([this] { work(); });
}

Overlap::~Overlap() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void Overlap::work() {
  for (;;) {
    const std::function<void()>* task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || task_ != nullptr; });
      if (stop_) return;
      task = task_;
    }
    std::exception_ptr error;
    try {
      (*task)();
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      error_ = error;
      task_ = nullptr;
      busy_ = false;
    }
    done_.notify_one();
  }
}

void Overlap::run(const std::function<void()>& first, const std::function<void()>& second) {
  if (!concurrent()) {
    first();
    second();
    return;
  }
  {
    std::lock_guard lock(mutex_);
    task_ = &second;
    busy_ = true;
  }
  wake_.notify_one();
  std::exception_ptr error;
  try {
    first();
  } catch (...) {
    error = std::current_exception();
  }
  std::exception_ptr other;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return !busy_; });
    other = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
  if (other) std::rethrow_exception(other);
}

}  // namespace marl
