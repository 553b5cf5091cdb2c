#include "render/pixels.hpp"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace marl::render {

PixelObservation::PixelObservation(std::unique_ptr<Environment> inner, PixelOptions options)
    : EnvironmentWrapper(*inner), owned_(std::move(inner)), options_(options) {
  if (!can_render(*owned_)) throw std::invalid_argument("this environment has no renderer");
}

void PixelObservation::state(std::span<float> out) const {
  const cv::Mat frame = render_frame(*owned_, FrameOptions{options_.render_size});
  cv::Mat small;
  cv::resize(frame, small, cv::Size(options_.width, options_.height), 0, 0, cv::INTER_AREA);
  if (options_.grayscale) cv::cvtColor(small, small, cv::COLOR_BGR2GRAY);
  const int channels = small.channels();
  const auto plane = static_cast<std::size_t>(options_.width * options_.height);
  for (int y = 0; y < options_.height; ++y) {
    const auto* row = small.ptr<unsigned char>(y);
    for (int x = 0; x < options_.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        out[static_cast<std::size_t>(c) * plane +
            static_cast<std::size_t>(y * options_.width + x)] =
            static_cast<float>(row[x * channels + c]) / 255.0f;
      }
    }
  }
}

}  // namespace marl::render
