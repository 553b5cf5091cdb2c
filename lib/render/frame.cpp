#include "render/frame.hpp"

#include <stdexcept>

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
  return drawer->draw(env, options.size);
}

}  // namespace marl::render
