// The flight recorder of the 3-D viewer: the header, one frame per 1 / rate s of physics with
// the positions and attitudes the world had then, one decision row per step with the ages, an
// end row with the team return; the same bytes for the same episode.
#include "sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <sstream>

#include "envs/gridworld.hpp"
#include "test_support.hpp"

namespace marl::sim {
namespace {

std::shared_ptr<const UavTeamModel> mission() {
  UavTeamDef d;
  d.team = {"multirotor", "fixed_wing", "helicopter"};
  d.max_decisions = 5;
  d.wind.speed = 4;
  d.wind.gust_intensity = 1;
  d.start_jitter = 20;
  return std::make_shared<const UavTeamModel>(d);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The numbers of a row, in order (brackets, commas and the row's kind dropped).
std::vector<double> numbers(std::string row) {
  row = row.substr(row.find(',') + 1);
  for (char& c : row) {
    if (c == '[' || c == ']' || c == ',') c = ' ';
  }
  std::istringstream in(row);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// Records one patrol episode at `rate_hz` and returns the file's text; `seen` gets the world's
// positions and attitudes after every physics step of a twin episode played alongside.
std::string record(double rate_hz, std::vector<std::vector<double>>* seen = nullptr) {
  const auto model = mission();
  UavTeam team(model), twin(model);
  testing::TempDir dir;
  const TrajectoryRequest request{dir.path() / "t.jsonl", rate_hz, 1, "patrol"};
  if (seen) {
    twin.set_physics_observer([seen](const UavTeam& t) {
      std::vector<double> v;
      for (int i = 0; i < t.num_agents(); ++i) {
        const Eigen::Quaterniond q(t.world().body(i).rotation);
        for (int c = 0; c < 3; ++c) v.push_back(t.world().body(i).position[c]);
        for (double x : {q.w(), q.x(), q.y(), q.z()}) v.push_back(x);
      }
      seen->push_back(v);
    });
  }
  {
    TrajectoryRecorder recorder(team, team, request);
    Rng rng(3), twin_rng(3);
    recorder.reset(rng);
    twin.reset(twin_rng);
    std::vector<int> joint(3);
    std::vector<double> rewards(3), twin_rewards(3);
    for (StepStatus s; !s.truncated && !s.terminated;) {
      recorder.heuristic_action(joint);
      s = recorder.step(joint, rewards, rng);
      twin.step(joint, twin_rewards, twin_rng);
    }
    recorder.reset(rng);  // the next episode is past the first: not recorded
    recorder.close();
  }
  return testing::read_text(dir.path() / "t.jsonl");
}

TEST(Trajectory, FramesHoldTheFlightAtTheirRateAndDecisionsTheAges) {
  std::vector<std::vector<double>> seen;
  const std::vector<std::string> lines = lines_of(record(10, &seen));
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("\"format\": \"marl-run trajectory\", \"version\": 1"),
            std::string::npos);
  EXPECT_NE(lines[0].find("\"rate_hz\": 10.000000"), std::string::npos);
  EXPECT_NE(lines[0].find("{\"kind\": \"fixed_wing\""), std::string::npos);
  int frames = 0, decisions = 0, ends = 0;
  const int every = 10;  // physics steps of 0.01 s per sample at 10 Hz
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::string& row = lines[k];
    if (row.starts_with("[\"frame\"")) {
      const std::vector<double> v = numbers(row);  // episode, t, then 16 fields per vehicle
      ASSERT_EQ(v.size(), 2u + 3 * 16);
      EXPECT_EQ(v[0], 0);
      EXPECT_NEAR(v[1], frames * 0.1, 1e-9);
      if (frames > 0) {
        const std::vector<double>& truth = seen[static_cast<std::size_t>(frames * every - 1)];
        for (int i = 0; i < 3; ++i) {
          for (int c = 0; c < 7; ++c) {
            EXPECT_NEAR(v[2 + 16 * i + c], truth[static_cast<std::size_t>(7 * i + c)],
                        c < 3 ? 5e-5 : 5e-7)
                << "frame " << frames << " vehicle " << i << " field " << c;
          }
        }
      }
      ++frames;
    } else if (row.starts_with("[\"decision\"")) {
      const std::vector<double> v = numbers(row);
      EXPECT_EQ(v[1], decisions);
      // episode, k, t, then 3 actions and 3 rewards (none at the reset), 9 true ages and 3 x 9
      // believed ages
      EXPECT_EQ(v.size(), 3u + (decisions ? 6 : 0) + 9 + 27) << row;
      ++decisions;
    } else if (row.starts_with("[\"end\"")) {
      ++ends;
    } else {
      ADD_FAILURE() << row;
    }
  }
  EXPECT_EQ(frames, 5 * 10 * 10 + 1) << "50 s of flight at 10 Hz and the start";
  EXPECT_EQ(decisions, 6);
  EXPECT_EQ(ends, 1) << "the second episode is not recorded";
}

TEST(Trajectory, TheRateIsRoundedToWholePhysicsStepsAndTheBytesRepeat) {
  const std::string a = record(30);
  EXPECT_NE(a.find("\"rate_hz\": 33.333333"), std::string::npos) << "every 3 steps of 0.01 s";
  EXPECT_EQ(record(30), a);
}

TEST(Trajectory, OnlyTheUavWorldIsRecorded) {
  UavTeam team(mission());
  EXPECT_EQ(find_uav_team(team), &team);
  EXPECT_EQ(EnvironmentHooks::global().trajectory_unavailable(team), "");
  envs::GridWorld grid(testing::textbook_world());
  EXPECT_EQ(find_uav_team(grid), nullptr);
  EXPECT_NE(EnvironmentHooks::global().trajectory_unavailable(grid).find("uav_team"),
            std::string::npos);
}

}  // namespace
}  // namespace marl::sim
