#include <opencv2/imgproc.hpp>

#include <cmath>

#include "envs/cartpole.hpp"
#include "render/drawing.hpp"
#include "render/frame.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;  // the domain drawn here

cv::Mat cart_pole(const CartPole& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const auto& s = env.physics();
  const double scale = size / 4.8;  // the track is +-2.4 m
  const int ground = static_cast<int>(0.7 * size);
  cv::line(img, {0, ground}, {size, ground}, kBlocked, 2);
  const cv::Point cart(static_cast<int>(size / 2 + s.x * scale), ground - 10);
  cv::rectangle(img, cart - cv::Point(25, 12), cart + cv::Point(25, 12), agent_colour(0),
                cv::FILLED);
  const double pole = 1.0 * scale;  // drawn 2 x the half-length 0.5 m
  const cv::Point tip = cart + cv::Point(static_cast<int>(pole * std::sin(s.theta)),
                                         static_cast<int>(-pole * std::cos(s.theta)));
  cv::line(img, cart, tip, agent_colour(1), 6, cv::LINE_AA);
  return img;
}

// The UAV world: cells shaded by age (white just seen, dark red at or beyond one sweep of the
// area), the base, every vehicle drawn by type with heading, trail, energy bar and links.

[[maybe_unused]] const bool registered =
    DrawerRegistry::global().add(drawer_for<CartPole>("cartpole", &cart_pole));

}  // namespace
}  // namespace marl::render
