#include <opencv2/imgproc.hpp>

#include "envs/blocksworld.hpp"
#include "render/drawing.hpp"
#include "render/frame.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;  // the domain drawn here

cv::Mat blocks_world(const BlocksWorld& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const BlocksWorldModel& m = env.model();
  const Stacks stacks = m.unrank(env.tabular_state());
  const int n = m.blocks();
  const int columns = std::max<int>(static_cast<int>(stacks.size()), 1);
  const double w = 0.9 * size / std::max(columns, n);
  const double x0 = (size - w * columns) / 2, floor_y = 0.92 * size;
  cv::line(img, {0, static_cast<int>(floor_y)}, {size, static_cast<int>(floor_y)}, kBlocked, 2);
  for (int s = 0; s < columns; ++s) {  // the floor slots, empty or not
    const int x = static_cast<int>(x0 + s * w + 0.05 * w);
    cv::rectangle(img, {x, static_cast<int>(floor_y) + 3},
                  {x + static_cast<int>(0.9 * w), static_cast<int>(floor_y) + 9}, kGrid,
                  cv::FILLED);
  }
  for (std::size_t s = 0; s < stacks.size(); ++s) {
    for (std::size_t level = 0; level < stacks[s].size(); ++level) {
      const int block = stacks[s][level];
      const cv::Rect box(static_cast<int>(x0 + s * w + 0.05 * w),
                         static_cast<int>(floor_y - (level + 1) * w * 0.9),
                         static_cast<int>(0.9 * w), static_cast<int>(0.85 * w));
      cv::rectangle(img, box, agent_colour(block), cv::FILLED);
      cv::rectangle(img, box, kBlack, 1);
      const std::string label(1, static_cast<char>('A' + block));
      text(img, label, {box.x + box.width / 3, box.y + 2 * box.height / 3}, 0.5 * w / 60, kWhite);
    }
  }
  return img;
}

[[maybe_unused]] const bool registered =
    DrawerRegistry::global().add(drawer_for<BlocksWorld>("blocksworld", &blocks_world));

}  // namespace
}  // namespace marl::render
