#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>

#include "render/frame.hpp"
#include "render/wrapper.hpp"

namespace marl::render {

/// An MJPG .avi written with OpenCV's built-in writer (no FFmpeg needed; the same frames give
/// the same bytes), through the media module (render/media.hpp). Written under a temporary name
/// and renamed by close(), so a killed run leaves no half file under the final name.
class VideoFile {
 public:
  VideoFile(std::filesystem::path path, int size, double fps);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  void write(const cv::Mat& frame);
  void close();
  int frames() const { return frames_; }

 private:
  std::filesystem::path path_, temporary_;
  cv::Size size_;
  void* writer_ = nullptr;  ///< the media module's writer, until close()
  int frames_ = 0;
};

/// Records a frame of the wrapped environment after every reset and step into a VideoFile,
/// for up to `max_episodes` episodes; later episodes pass through unrecorded. The frames are
/// annotated (FrameOptions::annotate) with the return so far.
class VideoRecorder final : public EnvironmentWrapper {
 public:
  VideoRecorder(Environment& inner, VideoFile& video, FrameOptions options, int max_episodes);

  void reset(Rng& rng) override;
  StepStatus step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) override;
  int episodes_recorded() const { return episodes_; }
  /// The frame options of the state now: annotated, with the team's return so far (the sum of
  /// every agent's rewards since the last reset).
  FrameOptions annotated() const;

 private:
  VideoFile& video_;
  FrameOptions options_;
  int max_episodes_;
  int episodes_ = 0;
  double episode_return_ = 0;
};

/// A PNG snapshot of the environment's current state.
void write_png(const Environment& env, const std::filesystem::path& path,
               const FrameOptions& options = {});

}  // namespace marl::render
