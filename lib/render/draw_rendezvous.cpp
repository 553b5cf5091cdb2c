#include <opencv2/imgproc.hpp>

#include "envs/rendezvous.hpp"
#include "render/drawing.hpp"
#include "render/frame.hpp"

namespace marl::render {
namespace {

using namespace marl::envs;  // the domain drawn here

cv::Mat rendezvous(const Rendezvous& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const RendezvousModel& m = env.model();
  const GridMap& map = m.map();
  const GridLayout g(map.rows, map.cols, size);
  draw_map(img, map, g);
  for (int cell = 0; cell < m.num_cells(); ++cell) {
    if (std::isnan(m.meeting_reward(cell))) continue;
    const cv::Rect box = g.rect(m.row_of(cell), m.col_of(cell));
    cv::rectangle(img, box, kMeeting, cv::FILLED);
    cv::rectangle(img, box, kGrid, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2g", m.meeting_reward(cell));
    text(img, buf, {box.x + 3, box.y + box.height - 4}, 0.35 * g.cell / 60, kBlack);
  }
  const auto& cells = env.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    // Agents sharing a cell are fanned out around its centre.
    int shared = 0, rank = 0;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (cells[j] == cells[i]) {
        if (j < i) ++rank;
        ++shared;
      }
    }
    cv::Point c = g.centre(m.row_of(cells[i]), m.col_of(cells[i]));
    if (shared > 1) {
      const double a = 2 * std::numbers::pi * rank / shared;
      c += cv::Point(static_cast<int>(0.22 * g.cell * std::cos(a)),
                     static_cast<int>(0.22 * g.cell * std::sin(a)));
    }
    const int radius = static_cast<int>(g.cell * (shared > 1 ? 0.17 : 0.28));
    cv::circle(img, c, radius, agent_colour(static_cast<int>(i)), cv::FILLED, cv::LINE_AA);
    text(img, std::to_string(i), c + cv::Point(-radius / 3, radius / 3), 0.3 * g.cell / 60, kWhite);
  }
  return img;
}

[[maybe_unused]] const bool registered =
    DrawerRegistry::global().add(drawer_for<Rendezvous>("rendezvous", &rendezvous));

}  // namespace
}  // namespace marl::render
