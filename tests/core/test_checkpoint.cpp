// StateArchive: one function lists a state for both directions of a checkpoint.
#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/error.hpp"

namespace marl {
namespace {

struct Part {
  std::vector<double> kept;
  void save(StateWriter& w) const { w.put_vector(kept); }
  void load(StateReader& r) { r.get_vector(kept); }
};

struct State {
  long long step = 0;
  double value = 0;
  std::uint8_t flag = 0;
  std::vector<int> list;
  std::vector<float> fixed = std::vector<float>(3, 0.0f);
  Part part;

  void state(StateArchive& a) {
    a.counter(step, 1LL, 100LL, "step");
    a.values(value, flag);
    a.vector(list);
    a.array(std::span<float>(fixed));
    a.part(part);
    a.finish("the test");
  }
};

State example() {
  State s;
  s.step = 42;
  s.value = -1.25;
  s.flag = 1;
  s.list = {3, 1, 4, 1, 5};
  s.fixed = {0.5f, 1.5f, 2.5f};
  s.part.kept = {9.0, 8.0};
  return s;
}

std::string saved(State& s) {
  StateWriter w;
  StateArchive a(w);
  s.state(a);
  return w.bytes();
}

// What is saved reads back into a fresh state, and the bytes are those of the plain writer's
// calls in the same order: the checkpoint format does not depend on the archive.
TEST(StateArchive, OneFunctionSavesAndRestoresTheSameState) {
  State s = example();
  const std::string bytes = saved(s);
  StateWriter plain;
  plain.put(42LL);
  plain.put(-1.25);
  plain.put(std::uint8_t{1});
  plain.put_vector(std::vector<int>{3, 1, 4, 1, 5});
  plain.put_array(std::span<const float>(s.fixed));
  plain.put_vector(std::vector<double>{9.0, 8.0});
  EXPECT_EQ(bytes, plain.bytes());

  State back;
  StateReader r(bytes, "test.bin");
  StateArchive a(r);
  back.state(a);
  EXPECT_EQ(back.step, 42);
  EXPECT_EQ(back.value, -1.25);
  EXPECT_EQ(back.flag, 1);
  EXPECT_EQ(back.list, s.list);
  EXPECT_EQ(back.fixed, s.fixed);
  EXPECT_EQ(back.part.kept, s.part.kept);
}

// Saving only reads: twice gives the same bytes, and a counting writer counts them.
TEST(StateArchive, SavingChangesNothing) {
  State s = example();
  const std::string first = saved(s);
  EXPECT_EQ(saved(s), first);
  StateWriter count = StateWriter::counting();
  StateArchive a(count);
  s.state(a);
  EXPECT_EQ(count.size(), first.size());
}

std::string refusal(const std::string& bytes) {
  State back;
  StateReader r(bytes, "test.bin");
  StateArchive a(r);
  try {
    back.state(a);
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

// Restoring refuses a counter out of the run's range, an array of another length and bytes
// left over, naming the checkpoint's problem; require() refuses only while restoring.
TEST(StateArchive, RestoringRefusesWhatDoesNotFitTheRun) {
  State far = example();
  far.step = 1000;
  EXPECT_NE(refusal(saved(far)).find("holds step 1000, outside this run's [1, 100]"),
            std::string::npos);
  State longer = example();
  longer.fixed.push_back(3.5f);
  EXPECT_NE(refusal(saved(longer)).find("holds an array of 4 values where this run has 3"),
            std::string::npos);
  State s = example();
  EXPECT_NE(refusal(saved(s) + "x").find("holds more than the test's state"), std::string::npos);
  EXPECT_NE(refusal(saved(s).substr(0, 20)).find("is truncated"), std::string::npos);

  StateWriter w;
  StateArchive saving(w);
  EXPECT_NO_THROW(saving.require(false, "never while saving"));
  const std::string empty;
  StateReader r(empty, "test.bin");
  StateArchive restoring(r);
  EXPECT_THROW(restoring.require(false, "does not fit"), InputError);
}

}  // namespace
}  // namespace marl
