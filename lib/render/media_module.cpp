// libmarl_media.so: the only code that needs OpenCV's image and video I/O (lib/render/media.hpp).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "render/media.hpp"

namespace {

void* open_video(const char* path, double fps, int width, int height, std::string& error) {
  auto* writer = new cv::VideoWriter();
  if (!writer->open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                    cv::Size(width, height), true)) {
    delete writer;
    error = std::string("cannot open video file ") + path;
    return nullptr;
  }
  return writer;
}

void write_video(void* video, const cv::Mat& frame) {
  static_cast<cv::VideoWriter*>(video)->write(frame);
}

void close_video(void* video) {
  auto* writer = static_cast<cv::VideoWriter*>(video);
  writer->release();
  delete writer;
}

bool write_png(const char* path, const cv::Mat& image) {
  return cv::imwrite(path, image);
}

constexpr marl::render::MediaWriters kWriters{&open_video, &write_video, &close_video, &write_png};

}  // namespace

extern "C" const marl::render::MediaWriters* marl_media_writers() {
  return &kWriters;
}
