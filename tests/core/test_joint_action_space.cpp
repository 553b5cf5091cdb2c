// The joint action index: agent 0 fastest, a bijection, and refused where it cannot be an int.
#include "core/joint_action_space.hpp"

#include <gtest/gtest.h>

#include <set>

namespace marl {
namespace {

TEST(JointActionSpace, MixedRadixWithAgentZeroFastest) {
  const JointActionSpace space({3, 2, 4});
  EXPECT_EQ(space.agents(), 3);
  EXPECT_EQ(space.size(), 24.0);
  EXPECT_EQ(space.max_actions(), 4);
  EXPECT_EQ(space.total_actions(), 9);
  const int a[] = {2, 1, 3};
  EXPECT_EQ(space.encode(a), 2 + 3 * (1 + 2 * 3));
  std::set<int> seen;
  std::vector<int> per(3);
  for (int j = 0; j < 24; ++j) {
    space.decode(j, per);
    EXPECT_EQ(space.encode(per), j);
    seen.insert(j);
  }
  EXPECT_EQ(seen.size(), 24u);
}

TEST(JointActionSpace, RefusesOutOfRangeActionsAndUnindexableSpaces) {
  const JointActionSpace space({2, 2});
  const int bad[] = {0, 2};
  EXPECT_THROW((void)space.encode(bad), std::out_of_range);
  EXPECT_THROW(JointActionSpace({2, 0}), std::invalid_argument);
  const JointActionSpace huge(std::vector<int>(16, 6));  // 6^16 ~ 2.8e12
  EXPECT_FALSE(huge.indexable());
  EXPECT_NEAR(huge.size(), 2821109907456.0, 1);
  std::vector<int> per(16, 0);
  EXPECT_THROW((void)huge.encode(per), std::logic_error);
}

}  // namespace
}  // namespace marl
