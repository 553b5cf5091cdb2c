#include <opencv2/imgproc.hpp>

#include "envs/pst.hpp"
#include "render/drawing.hpp"
#include "render/frame.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;  // the domain drawn here

// The four locations as columns, one lane per UAV; a UAV is a disc with its fuel, a bar above it
// for the actuator and one to its right for the sensor (red when failed). A line joins comms and
// surveil while comms is covered, green when surveillance pays.
cv::Mat pst(const Pst& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const PstModel& m = env.model();
  const int n = env.num_agents();
  const double col = size / 4.0, lane = 0.8 * size / n, top = 0.12 * size;
  static const char* const kNames[] = {"base", "refuel", "comms", "surveil"};
  for (int c = 0; c < PstModel::kLocations; ++c) {
    const cv::Rect box(static_cast<int>(c * col + 0.08 * col), static_cast<int>(top),
                       static_cast<int>(0.84 * col), static_cast<int>(n * lane));
    cv::rectangle(img, box, kGrid, 2);
    text(img, kNames[c], {box.x + 4, static_cast<int>(0.08 * size)}, 0.45 * size / 400, kBlack);
  }
  const bool covered = m.comms_covered(env.locals());
  if (covered) {
    const bool paying = m.state_reward(env.locals()) > 0;
    const int y = static_cast<int>(top + n * lane + 0.04 * size);
    cv::line(img, {static_cast<int>(2.5 * col), y}, {static_cast<int>(3.5 * col), y},
             paying ? kGoal : kBlack, 3, cv::LINE_AA);
  }
  const cv::Scalar failed(40, 40, 220);
  for (int i = 0; i < n; ++i) {
    const PstUav u = env.uav(i);
    const cv::Point c(static_cast<int>((u.location + 0.5) * col),
                      static_cast<int>(top + (i + 0.5) * lane));
    const int r = static_cast<int>(std::min(0.25 * col, 0.3 * lane));
    cv::circle(img, c, r, agent_colour(i), cv::FILLED, cv::LINE_AA);
    text(img, std::to_string(u.fuel), c + cv::Point(-r / 2, r / 3), 0.5 * r / 20, kWhite);
    cv::rectangle(img, cv::Rect(c.x - r / 2, c.y - r - r / 3 - 2, r, r / 3),
                  u.actuator ? kBlack : failed, cv::FILLED);
    cv::rectangle(img, cv::Rect(c.x + r + 2, c.y - r / 2, r / 3, r), u.sensor ? kBlack : failed,
                  cv::FILLED);
  }
  return img;
}

[[maybe_unused]] const bool registered = DrawerRegistry::global().add(drawer_for<Pst>("pst", &pst));

}  // namespace
}  // namespace marl::render
