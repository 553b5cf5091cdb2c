#pragma once

#include <opencv2/core.hpp>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/environment.hpp"

namespace marl::render {

/// Top-down pictures of the domains. Frames are 8-bit BGR images of `size` x `size` pixels,
/// drawn from the environment's current state only (a function of the state, so a replayed
/// episode gives the same frames).
struct FrameOptions {
  int size = 480;
  /// Draw what a person watching needs and a learner must not see (the domain's legend and
  /// colour scales, the return so far): videos and snapshots, never pixel observations.
  bool annotate = false;
  /// The team's return so far in the episode, drawn in the top corner where annotated.
  double episode_return = std::numeric_limits<double>::quiet_NaN();
};

/// How one domain is drawn. Each domain's drawer lives in its own file (draw_<domain>.cpp) and
/// registers itself, so a new environment touches no central file:
///
///   const bool registered = DrawerRegistry::global().add(drawer_for<GridWorld>("gridworld", &f));
struct Drawer {
  std::string name;
  std::function<bool(const Environment&)> draws;  ///< whether this drawer is for `env`
  std::function<cv::Mat(const Environment&, int size)> draw;
  /// The domain's annotations drawn onto its frame (FrameOptions::annotate), or none.
  std::function<void(const Environment&, cv::Mat& frame)> annotate;
};

class DrawerRegistry {
 public:
  static DrawerRegistry& global();
  bool add(Drawer drawer);
  /// The drawer of an (unwrapped) environment, or nullptr.
  const Drawer* find(const Environment& env) const;

 private:
  std::vector<Drawer> drawers_;
};

/// The drawer of the domain type T, drawn by `draw(env, size)` and annotated by `annotate`.
template <class T>
Drawer drawer_for(std::string name, cv::Mat (*draw)(const T&, int),
                  void (*annotate)(const T&, cv::Mat&) = nullptr) {
  Drawer d{
      std::move(name),
      [](const Environment& env) { return dynamic_cast<const T*>(&env) != nullptr; },
      [draw](const Environment& env, int size) { return draw(dynamic_cast<const T&>(env), size); },
      {}};
  if (annotate) {
    d.annotate = [annotate](const Environment& env, cv::Mat& frame) {
      annotate(dynamic_cast<const T&>(env), frame);
    };
  }
  return d;
}

/// Whether there is a renderer for this environment's domain.
bool can_render(const Environment& env);
/// Throws std::invalid_argument for a domain without a renderer.
cv::Mat render_frame(const Environment& env, const FrameOptions& options = {});

}  // namespace marl::render
