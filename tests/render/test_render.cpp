// Frames of every domain, MJPG video files, PNG snapshots and pixel observations.
#include "render/frame.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/videoio.hpp>

#include "envs/blocksworld.hpp"
#include "envs/cartpole.hpp"
#include "envs/gridworld.hpp"
#include "envs/pst.hpp"
#include "envs/rendezvous.hpp"
#include "render/drawing.hpp"
#include "render/pixels.hpp"
#include "render/video.hpp"
#include "sim/uav_team.hpp"
#include "test_support.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;
using namespace marl::rl;

std::unique_ptr<Environment> make(const std::string& domain) {
  const auto dir = testing::source_dir() / "configs/maps";
  if (domain == "gridworld") {
    return std::make_unique<GridWorld>(
        std::make_shared<const GridWorldModel>(load_grid_map(dir / "4x3.txt"), GridWorldDef{}));
  }
  if (domain == "rendezvous") {
    return std::make_unique<Rendezvous>(std::make_shared<const RendezvousModel>(
        load_grid_map(dir / "rendezvous5x5.txt", GridMapOptions{.several_starts = true}),
        RendezvousDef{}));
  }
  if (domain == "blocksworld") {
    BlocksWorldDef d;
    d.blocks = 4;
    d.random_start = true;
    return std::make_unique<BlocksWorld>(std::make_shared<const BlocksWorldModel>(d));
  }
  if (domain == "cartpole") return std::make_unique<CartPole>();
  if (domain == "pst") return std::make_unique<Pst>(std::make_shared<const PstModel>(PstDef{}));
  sim::UavTeamDef d;
  d.team = {"multirotor", "helicopter", "fixed_wing"};
  d.rows = 2;
  d.cols = 3;
  d.cell_size = 250;
  d.communication = sim::Communication::Range;
  d.comm_range = 300;
  return std::make_unique<sim::UavTeam>(std::make_shared<const sim::UavTeamModel>(d));
}

// Steps cycling every agent through its actions (the next valid one where masked actions are
// forbidden), so that something moves in every domain.
void advance(Environment& env, Rng& rng, int steps) {
  std::vector<int> a(static_cast<std::size_t>(env.num_agents()));
  std::vector<double> r(a.size());
  std::vector<std::uint8_t> mask;
  for (int k = 0; k < steps; ++k) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const int n = env.num_actions(static_cast<int>(i));
      mask.assign(static_cast<std::size_t>(n), 1);
      if (env.forbids_masked_actions()) env.action_mask(static_cast<int>(i), mask);
      int pick = k % n;
      while (!mask[static_cast<std::size_t>(pick)]) pick = (pick + 1) % n;
      a[i] = pick;
    }
    const StepStatus s = env.step(a, r, rng);
    if (s.terminated || s.truncated) env.reset(rng);
  }
}

class EveryDomain : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryDomain, FramesHaveTheRequestedSizeAndFollowTheState) {
  auto env = make(GetParam());
  ASSERT_TRUE(can_render(*env));
  Rng rng(3);
  env->reset(rng);
  const cv::Mat first = render_frame(*env, FrameOptions{200});
  EXPECT_EQ(first.rows, 200);
  EXPECT_EQ(first.cols, 200);
  EXPECT_EQ(first.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(first, render_frame(*env, FrameOptions{200}), cv::NORM_INF), 0)
      << "a frame is a function of the state";
  advance(*env, rng, 6);
  const cv::Mat later = render_frame(*env, FrameOptions{200});
  EXPECT_GT(cv::norm(first, later, cv::NORM_L1), 0) << "the picture moves with the state";
}

INSTANTIATE_TEST_SUITE_P(Render, EveryDomain,
                         ::testing::Values("gridworld", "rendezvous", "blocksworld", "cartpole",
                                           "pst", "uav_team"));

// Annotations (a legend, the age scale, the return so far) are for people: only where asked,
// only in the frame's margins, so the picture of the state (and a pixel observation) is the
// same with or without them.
TEST(Annotations, AreDrawnOnlyWhereAskedAndOnlyInTheMargins) {
  auto env = make("uav_team");
  Rng rng(3);
  env->reset(rng);
  advance(*env, rng, 3);
  const int size = 240;
  const cv::Mat plain = render_frame(*env, FrameOptions{size});
  EXPECT_EQ(cv::norm(plain, render_frame(*env, FrameOptions{size, false, 5.0}), cv::NORM_INF), 0);
  const cv::Mat legend = render_frame(*env, FrameOptions{size, true});
  const cv::Mat both = render_frame(*env, FrameOptions{size, true, -12.5});
  const cv::Rect inner(0, size / 20, size, size - 2 * (size / 20));
  EXPECT_EQ(cv::norm(plain(inner), legend(inner), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(plain(inner), both(inner), cv::NORM_INF), 0);
  const cv::Rect top_left(0, 0, size / 2, size / 20), top_right(size / 2, 0, size / 2, size / 20);
  const cv::Rect bottom(size / 3, size - size / 20, size - size / 3, size / 20);
  EXPECT_EQ(cv::norm(plain(top_left), legend(top_left), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(legend(top_left), both(top_left), cv::NORM_L1), 0) << "the return";
  EXPECT_GT(cv::norm(plain(top_right), legend(top_right), cv::NORM_L1), 0) << "the age scale";
  EXPECT_GT(cv::norm(plain(bottom), legend(bottom), cv::NORM_L1), 0) << "the legend";
  // The scale runs from a fresh cell's white to the oldest's red, and the legend shows each
  // vehicle's colour.
  const auto holds = [](const cv::Mat& m, cv::Scalar bgr) {
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols; ++c) {
        const cv::Vec3b p = m.at<cv::Vec3b>(r, c);
        if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(holds(legend(top_right), cv::Scalar(0, 51, 255)));
  for (int i = 0; i < env->num_agents(); ++i) {
    EXPECT_TRUE(holds(legend(bottom), kAgents[i])) << i;
  }
}

// A video's frames carry the return so far: the sum of every agent's rewards since the reset.
TEST(Video, TheReturnSoFarIsTheSumOfTheRewardsSinceTheReset) {
  testing::TempDir dir;
  auto env = make("uav_team");
  VideoFile video(dir.path() / "r.avi", 96, 4.0);
  VideoRecorder recorder(*env, video, FrameOptions{96}, 1);
  Rng rng(2);
  recorder.reset(rng);
  EXPECT_EQ(recorder.annotated().episode_return, 0);
  std::vector<int> a(static_cast<std::size_t>(env->num_agents()), 1);
  std::vector<double> r(a.size());
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    recorder.step(a, r, rng);
    for (const double x : r) sum += x;
  }
  EXPECT_TRUE(recorder.annotated().annotate);
  EXPECT_DOUBLE_EQ(recorder.annotated().episode_return, sum);
  recorder.reset(rng);
  EXPECT_EQ(recorder.annotated().episode_return, 0);
  video.close();
}

std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Video, WritesAReadableMjpgFileByteForByte) {
  testing::TempDir dir;
  const auto record = [&](const std::filesystem::path& path) {
    auto env = make("uav_team");
    VideoFile video(path, 160, 4.0);
    VideoRecorder recorder(*env, video, FrameOptions{160}, 1);
    Rng rng(5);
    recorder.reset(rng);
    advance(recorder, rng, 6);
    video.close();
    return video.frames();
  };
  EXPECT_EQ(record(dir.path() / "a.avi"), 7);
  record(dir.path() / "b.avi");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.avi.partial.avi"));
  EXPECT_EQ(bytes(dir.path() / "a.avi"), bytes(dir.path() / "b.avi"));
  cv::VideoCapture in((dir.path() / "a.avi").string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(in.isOpened());
  EXPECT_EQ(static_cast<int>(in.get(cv::CAP_PROP_FRAME_COUNT)), 7);
  cv::Mat frame;
  int frames = 0;
  while (in.read(frame)) {
    EXPECT_EQ(frame.rows, 160);
    EXPECT_EQ(frame.cols, 160);
    ++frames;
  }
  EXPECT_EQ(frames, 7);
}

TEST(Video, RecordsOnlyTheFirstEpisodes) {
  testing::TempDir dir;
  auto env = make("gridworld");
  VideoFile video(dir.path() / "g.avi", 96, 4.0);
  VideoRecorder recorder(*env, video, FrameOptions{96}, 1);
  Rng rng(1);
  recorder.reset(rng);
  advance(recorder, rng, 2);
  recorder.reset(rng);  // a second episode: not recorded
  advance(recorder, rng, 2);
  video.close();
  EXPECT_EQ(video.frames(), 3);
  write_png(recorder, dir.path() / "last.png", FrameOptions{96});
  EXPECT_EQ(bytes(dir.path() / "last.png").substr(1, 3), "PNG");
}

TEST(PixelObservation, IsTheDownsampledFrame) {
  PixelObservation env(make("gridworld"), PixelOptions{12, 9, true, 96});
  EXPECT_EQ(env.state_shape(), (std::vector<int>{1, 9, 12}));
  Rng rng(0);
  env.reset(rng);
  std::vector<float> a(9 * 12), b(9 * 12);
  env.state(a);
  for (float v : a) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  advance(env, rng, 1);  // the agent moves (or slips): the picture changes or not, the range holds
  std::vector<int> up = {0};
  std::vector<double> r(1);
  for (int k = 0; k < 3; ++k) env.step(up, r, rng);
  env.state(b);
  EXPECT_NE(a, b);
  // RGB has three planes; a white pixel is 1 in each.
  PixelObservation rgb(make("gridworld"), PixelOptions{8, 8, false, 64});
  EXPECT_EQ(rgb.state_shape(), (std::vector<int>{3, 8, 8}));
  rgb.reset(rng);
  std::vector<float> c(3 * 64);
  rgb.state(c);
  EXPECT_FLOAT_EQ(c[0], 1.0f);  // the corner is the white margin
  EXPECT_FLOAT_EQ(c[64], 1.0f);
  EXPECT_FLOAT_EQ(c[128], 1.0f);
}

}  // namespace
}  // namespace marl::render
