// Overlap: two pieces of work at once on a worker, or one after the other without it; errors
// come back once both have finished, the first piece's before the second's.
#include "core/overlap.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace marl {
namespace {

TEST(Overlap, OneThreadDoesTheFirstThenTheSecond) {
  Overlap overlap(1);
  EXPECT_FALSE(overlap.concurrent());
  std::vector<int> order;
  overlap.run([&] { order.push_back(1); }, [&] { order.push_back(2); });
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

// Each waits until the other has started: only two threads at once can finish this.
TEST(Overlap, TwoThreadsDoBothAtOnceRoundAfterRound) {
  Overlap overlap(2);
  ASSERT_TRUE(overlap.concurrent());
  for (int round = 0; round < 200; ++round) {
    std::atomic<int> started{0};
    std::thread::id first_id, second_id;
    const auto meet = [&] {
      ++started;
      while (started.load() < 2) std::this_thread::yield();
    };
    overlap.run(
        [&] {
          first_id = std::this_thread::get_id();
          meet();
        },
        [&] {
          second_id = std::this_thread::get_id();
          meet();
        });
    EXPECT_EQ(first_id, std::this_thread::get_id());
    EXPECT_NE(second_id, first_id);
  }
}

TEST(Overlap, ErrorsComeBackAfterBothFinishedTheFirstsFirst) {
  for (int threads : {1, 2}) {
    Overlap overlap(threads);
    bool second_done = false;
    EXPECT_THROW(
        overlap.run([] { throw std::runtime_error("first"); }, [&] { second_done = true; }),
        std::runtime_error);
    // On one thread the second never starts after the first threw; on two it runs to its end.
    EXPECT_EQ(second_done, threads == 2);
    try {
      overlap.run([] { throw std::invalid_argument("first"); },
                  [] { throw std::runtime_error("second"); });
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument&) {
    }
    try {
      overlap.run([] {}, [] { throw std::runtime_error("second"); });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "second");
    }
    // And it still works afterwards.
    int done = 0;
    overlap.run([&] { ++done; }, [&] { ++done; });
    EXPECT_EQ(done, 2);
  }
}

}  // namespace
}  // namespace marl
