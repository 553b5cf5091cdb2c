#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace marl::render {

/// The writers of videos and PNG files. They live in a module of their own (libmarl_media.so,
/// built beside the programs), loaded on first use: OpenCV's image and video I/O pull in some
/// two hundred shared libraries, which every run would otherwise load at start-up, rendering or
/// not (docs/design.md, "Start-up").
struct MediaWriters {
  /// An MJPG .avi writer (OpenCV's built-in one: no FFmpeg, the same frames give the same
  /// bytes), or nullptr with the reason in `error`.
  void* (*open_video)(const char* path, double fps, int width, int height, std::string& error);
  /// Appends one width x height BGR frame.
  void (*write_video)(void* video, const cv::Mat& frame);
  /// Finishes the file and frees the writer.
  void (*close_video)(void* video);
  /// Writes a PNG; false on failure.
  bool (*write_png)(const char* path, const cv::Mat& image);
};

/// The loaded writers; throws std::runtime_error naming the module and why it did not load.
const MediaWriters& media_writers();
/// Empty when the writers load, else why not (for the check before a run starts).
std::string media_unavailable();

}  // namespace marl::render

/// The module's one entry point (what media_writers() looks up).
extern "C" const marl::render::MediaWriters* marl_media_writers();
