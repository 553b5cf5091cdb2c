#pragma once

#include <memory>

#include "render/frame.hpp"
#include "render/wrapper.hpp"

namespace marl::render {

struct PixelOptions {
  int width = 32, height = 32;
  bool grayscale = true;
  int render_size = 256;  ///< the frame is drawn at this size, then area-averaged down
};

/// The environment with its global state replaced by its rendered frame, downsampled: shape
/// (channels, height, width), values in [0, 1], channels gray or B, G, R. Local observations stay
/// the domain's own. For the convolutional networks.
class PixelObservation final : public EnvironmentWrapper {
 public:
  PixelObservation(std::unique_ptr<Environment> inner, PixelOptions options);

  std::vector<int> state_shape() const override {
    return {options_.grayscale ? 1 : 3, options_.height, options_.width};
  }
  void state(std::span<float> out) const override;

 private:
  std::unique_ptr<Environment> owned_;
  PixelOptions options_;
};

}  // namespace marl::render
