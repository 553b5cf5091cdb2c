#include <opencv2/imgproc.hpp>

#include "envs/gridworld.hpp"
#include "render/drawing.hpp"
#include "render/frame.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;  // the domain drawn here

cv::Mat grid_world(const GridWorld& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const GridMap& map = env.model().map();
  const GridLayout g(map.rows, map.cols, size);
  draw_map(img, map, g);
  const int s = env.position();
  cv::circle(img, g.centre(env.model().row_of(s), env.model().col_of(s)),
             static_cast<int>(g.cell * 0.3), agent_colour(0), cv::FILLED, cv::LINE_AA);
  return img;
}

[[maybe_unused]] const bool registered =
    DrawerRegistry::global().add(drawer_for<GridWorld>("gridworld", &grid_world));

}  // namespace
}  // namespace marl::render
