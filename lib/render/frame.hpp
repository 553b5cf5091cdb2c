#pragma once

#include <opencv2/core.hpp>

#include "core/environment.hpp"

namespace marl::render {

// Top-down pictures of the domains. Frames are 8-bit BGR images of `size` x `size` pixels,
// drawn from the environment's current state only (a function of the state, so a replayed
// episode gives the same frames).
struct FrameOptions {
  int size = 480;
};

// Whether there is a renderer for this environment's domain.
bool can_render(const Environment& env);
// Throws std::invalid_argument for a domain without a renderer.
cv::Mat render_frame(const Environment& env, const FrameOptions& options = {});

}  // namespace marl::render
