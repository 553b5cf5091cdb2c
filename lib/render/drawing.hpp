#pragma once

// What the domain drawers share: colours, text, the layout of a grid map in a square frame.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>

#include "envs/grid_map.hpp"

namespace marl::render {

inline const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(200, 200, 200),
    kBlocked(90, 90, 90), kGoal(80, 190, 80), kPit(70, 70, 220), kMeeting(60, 200, 230);
/// Distinguishable colours for agents (BGR).
inline const cv::Scalar kAgents[] = {{200, 120, 30}, {40, 120, 230}, {150, 60, 170},
                                     {60, 170, 60},  {30, 30, 200},  {140, 140, 20}};

inline cv::Scalar agent_colour(int i) {
  return kAgents[i % 6];
}

/// Annotations (FrameOptions::annotate) are written at this scale in the frame's top and bottom
/// margins, a twentieth of the frame each, where that is at least kAnnotationMargin pixels.
inline constexpr double kAnnotationScale = 0.3;
inline constexpr int kAnnotationMargin = 10;

inline void text(cv::Mat& img, const std::string& s, cv::Point at, double scale,
                 cv::Scalar colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

/// envs::Cell (row, col) of a rows x cols map drawn into a square canvas; row 0 at the top.
struct GridLayout {
  int rows, cols;
  double cell, x0, y0;
  GridLayout(int r, int c, int size) : rows(r), cols(c) {
    cell = 0.9 * size / std::max(r, c);
    x0 = (size - cell * c) / 2;
    y0 = (size - cell * r) / 2;
  }
  cv::Rect rect(int row, int col) const {
    return {static_cast<int>(x0 + col * cell), static_cast<int>(y0 + row * cell),
            static_cast<int>(cell), static_cast<int>(cell)};
  }
  cv::Point centre(int row, int col) const {
    return {static_cast<int>(x0 + (col + 0.5) * cell), static_cast<int>(y0 + (row + 0.5) * cell)};
  }
};

inline void draw_map(cv::Mat& img, const envs::GridMap& map, const GridLayout& g) {
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const envs::Cell cell = map.at(r, c);
      const cv::Rect box = g.rect(r, c);
      const cv::Scalar fill = cell == envs::Cell::Blocked ? kBlocked
                              : cell == envs::Cell::Goal  ? kGoal
                              : cell == envs::Cell::Pit   ? kPit
                                                          : kWhite;
      cv::rectangle(img, box, fill, cv::FILLED);
      cv::rectangle(img, box, kGrid, 1);
    }
  }
}

}  // namespace marl::render
