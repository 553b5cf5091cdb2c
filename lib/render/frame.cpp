#include "render/frame.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/drawing.hpp"
#include "render/wrapper.hpp"

namespace marl::render {

DrawerRegistry& DrawerRegistry::global() {
  static DrawerRegistry registry;
  return registry;
}

bool DrawerRegistry::add(Drawer drawer) {
  for (const auto& d : drawers_) {
    if (d.name == drawer.name) throw std::logic_error("drawer '" + drawer.name + "' twice");
  }
  drawers_.push_back(std::move(drawer));
  return true;
}

const Drawer* DrawerRegistry::find(const Environment& env) const {
  for (const auto& d : drawers_) {
    if (d.draws(env)) return &d;
  }
  return nullptr;
}

bool can_render(const Environment& wrapped) {
  return DrawerRegistry::global().find(unwrap(wrapped)) != nullptr;
}

cv::Mat render_frame(const Environment& wrapped, const FrameOptions& options) {
  const Environment& env = unwrap(wrapped);
  const Drawer* drawer = DrawerRegistry::global().find(env);
  if (!drawer) throw std::invalid_argument("no renderer for this environment");
  cv::Mat frame = drawer->draw(env, options.size);
  if (!options.annotate) return frame;
  if (drawer->annotate) drawer->annotate(env, frame);
  // In the top margin, a twentieth of the frame, which every drawer leaves (too thin to read
  // in frames under 200 pixels).
  if (std::isfinite(options.episode_return) && frame.rows / 20 >= kAnnotationMargin) {
    char caption[64];
    std::snprintf(caption, sizeof caption, "return so far %.2f", options.episode_return);
    text(frame, caption, {5, frame.rows / 20 - 4}, kAnnotationScale, kBlack);
  }
  return frame;
}

}  // namespace marl::render
