#include "render/video.hpp"

#include "render/media.hpp"

#include <stdexcept>

namespace marl::render {

const Environment& unwrap(const Environment& env) {
  const Environment* e = &env;
  while (const auto* w = dynamic_cast<const EnvironmentWrapper*>(e)) e = &w->inner();
  return *e;
}

VideoFile::VideoFile(std::filesystem::path path, int size, double fps)
    : path_(std::move(path)), size_(size, size) {
  temporary_ = path_;
  temporary_ += ".partial.avi";
  std::string error;
  writer_ = media_writers().open_video(temporary_.c_str(), fps, size, size, error);
  if (!writer_) throw std::runtime_error(error);
}

VideoFile::~VideoFile() {
  if (writer_) {
    media_writers().close_video(writer_);
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void VideoFile::write(const cv::Mat& frame) {
  if (!writer_) throw std::logic_error("video file already closed");
  if (frame.size() != size_ || frame.type() != CV_8UC3) {
    throw std::invalid_argument("video frames must be " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height) + " BGR images");
  }
  media_writers().write_video(writer_, frame);
  ++frames_;
}

void VideoFile::close() {
  if (!writer_) return;
  media_writers().close_video(writer_);
  writer_ = nullptr;
  std::filesystem::rename(temporary_, path_);
}

VideoRecorder::VideoRecorder(Environment& inner, VideoFile& video, FrameOptions options,
                             int max_episodes)
    : EnvironmentWrapper(inner), video_(video), options_(options), max_episodes_(max_episodes) {}

FrameOptions VideoRecorder::annotated() const {
  FrameOptions o = options_;
  o.annotate = true;
  o.episode_return = episode_return_;
  return o;
}

void VideoRecorder::reset(Rng& rng) {
  EnvironmentWrapper::reset(rng);
  ++episodes_;
  episode_return_ = 0;
  if (episodes_ <= max_episodes_) video_.write(render_frame(unwrap(*this), annotated()));
}

StepStatus VideoRecorder::step(std::span<const int> joint_action, std::span<double> rewards,
                               Rng& rng) {
  const StepStatus s = EnvironmentWrapper::step(joint_action, rewards, rng);
  for (const double r : rewards) episode_return_ += r;
  if (episodes_ <= max_episodes_) video_.write(render_frame(unwrap(*this), annotated()));
  return s;
}

void write_png(const Environment& env, const std::filesystem::path& path,
               const FrameOptions& options) {
  const cv::Mat frame = render_frame(unwrap(env), options);
  std::filesystem::path temporary = path;
  temporary += ".partial.png";
  if (!media_writers().write_png(temporary.c_str(), frame)) {
    throw std::runtime_error("cannot write " + path.string());
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace marl::render
