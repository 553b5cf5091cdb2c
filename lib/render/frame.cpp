#include "render/frame.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "envs/blocksworld.hpp"
#include "envs/cartpole.hpp"
#include "envs/gridworld.hpp"
#include "envs/rendezvous.hpp"
#include "render/wrapper.hpp"
#include "sim/attitude.hpp"
#include "sim/uav_team.hpp"

namespace marl::render {
namespace {

const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(200, 200, 200), kBlocked(90, 90, 90),
    kGoal(80, 190, 80), kPit(70, 70, 220), kMeeting(60, 200, 230);
// Distinguishable colours for agents (BGR).
const cv::Scalar kAgents[] = {{200, 120, 30}, {40, 120, 230}, {150, 60, 170},
                              {60, 170, 60},  {30, 30, 200},  {140, 140, 20}};

cv::Scalar agent_colour(int i) {
  return kAgents[i % 6];
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// Cell (row, col) of a rows x cols map drawn into a square canvas; row 0 at the top.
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

void draw_map(cv::Mat& img, const GridMap& map, const GridLayout& g) {
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const Cell cell = map.at(r, c);
      const cv::Rect box = g.rect(r, c);
      const cv::Scalar fill = cell == Cell::Blocked ? kBlocked
                              : cell == Cell::Goal  ? kGoal
                              : cell == Cell::Pit   ? kPit
                                                    : kWhite;
      cv::rectangle(img, box, fill, cv::FILLED);
      cv::rectangle(img, box, kGrid, 1);
    }
  }
}

cv::Mat grid_world(const GridWorld& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const GridMap& map = env.model().map();
  const GridLayout g(map.rows, map.cols, size);
  draw_map(img, map, g);
  const int s = env.position();
  cv::circle(img, g.centre(env.model().row_of(s), env.model().col_of(s)),
             static_cast<int>(g.cell * 0.3), agent_colour(0), cv::FILLED, cv::LINE_AA);
  return img;
}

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

cv::Mat blocks_world(const BlocksWorld& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const BlocksWorldModel& m = env.model();
  const Stacks stacks = m.unrank(env.tabular_state());
  const int n = m.blocks();
  const int columns = std::max<int>(static_cast<int>(stacks.size()), 1);
  const double w = 0.9 * size / std::max(columns, n);
  const double x0 = (size - w * columns) / 2, floor_y = 0.92 * size;
  cv::line(img, {0, static_cast<int>(floor_y)}, {size, static_cast<int>(floor_y)}, kBlocked, 2);
  for (int s = 0; s < columns; ++s) {  // the floor slots, empty or not
    const int x = static_cast<int>(x0 + s * w + 0.05 * w);
    cv::rectangle(img, {x, static_cast<int>(floor_y) + 3},
                  {x + static_cast<int>(0.9 * w), static_cast<int>(floor_y) + 9}, kGrid,
                  cv::FILLED);
  }
  for (std::size_t s = 0; s < stacks.size(); ++s) {
    for (std::size_t level = 0; level < stacks[s].size(); ++level) {
      const int block = stacks[s][level];
      const cv::Rect box(static_cast<int>(x0 + s * w + 0.05 * w),
                         static_cast<int>(floor_y - (level + 1) * w * 0.9),
                         static_cast<int>(0.9 * w), static_cast<int>(0.85 * w));
      cv::rectangle(img, box, agent_colour(block), cv::FILLED);
      cv::rectangle(img, box, kBlack, 1);
      const std::string label(1, static_cast<char>('A' + block));
      text(img, label, {box.x + box.width / 3, box.y + 2 * box.height / 3}, 0.5 * w / 60, kWhite);
    }
  }
  return img;
}

cv::Mat cart_pole(const CartPole& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const auto& s = env.physics();
  const double scale = size / 4.8;  // the track is +-2.4 m
  const int ground = static_cast<int>(0.7 * size);
  cv::line(img, {0, ground}, {size, ground}, kBlocked, 2);
  const cv::Point cart(static_cast<int>(size / 2 + s.x * scale), ground - 10);
  cv::rectangle(img, cart - cv::Point(25, 12), cart + cv::Point(25, 12), agent_colour(0),
                cv::FILLED);
  const double pole = 1.0 * scale;  // drawn 2 x the half-length 0.5 m
  const cv::Point tip = cart + cv::Point(static_cast<int>(pole * std::sin(s.theta)),
                                         static_cast<int>(-pole * std::cos(s.theta)));
  cv::line(img, cart, tip, agent_colour(1), 6, cv::LINE_AA);
  return img;
}

// The UAV world: cells shaded by age (white just seen, dark red at or beyond one sweep of the
// area), the base, every vehicle drawn by type with heading, trail, energy bar and links.
cv::Mat uav_team(const sim::UavTeam& env, int size) {
  cv::Mat img(size, size, CV_8UC3, kWhite);
  const sim::UavTeamDef& d = env.model().def();
  const double extent = d.cell_size * std::max(d.rows, d.cols);
  const double scale = 0.9 * size / extent, x0 = 0.05 * size, y0 = 0.05 * size;
  // World (x east, y north) to pixels (y down).
  const auto px = [&](const sim::Vec3& p) {
    return cv::Point(static_cast<int>(x0 + p.x() * scale),
                     static_cast<int>(y0 + (d.rows * d.cell_size - p.y()) * scale));
  };
  const double full_age = d.decision_seconds * env.model().num_cells();
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      const double a = std::min(1.0, env.age(r, c) / full_age);
      const cv::Scalar shade(255 * (1 - a), 255 * (1 - 0.8 * a), 255);
      const cv::Point top_left = px(sim::Vec3(c * d.cell_size, (r + 1) * d.cell_size, 0));
      const cv::Point bottom_right = px(sim::Vec3((c + 1) * d.cell_size, r * d.cell_size, 0));
      cv::rectangle(img, top_left, bottom_right, shade, cv::FILLED);
      cv::rectangle(img, top_left, bottom_right, kGrid, 1);
    }
  }
  const sim::Vec3 base = env.model().team()->base;
  const int base_px = std::max(4, static_cast<int>(env.model().team()->base_radius * scale));
  cv::rectangle(img, px(base) - cv::Point(base_px, base_px), px(base) + cv::Point(base_px, base_px),
                kGoal, 2);
  const sim::World& w = env.world();
  // Links: each linked vehicle to the base or to a linked vehicle in range.
  if (d.comm_range > 0) {
    for (int i = 0; i < w.size(); ++i) {
      if (!env.linked(i)) continue;
      const sim::Vec3& p = w.body(i).position;
      if ((p - base).norm() <= d.comm_range) cv::line(img, px(p), px(base), kGoal, 1, cv::LINE_AA);
      for (int j = i + 1; j < w.size(); ++j) {
        if (env.linked(j) && (p - w.body(j).position).norm() <= d.comm_range) {
          cv::line(img, px(p), px(w.body(j).position), kGoal, 1, cv::LINE_AA);
        }
      }
    }
  }
  for (int i = 0; i < w.size(); ++i) {
    const cv::Scalar colour = agent_colour(i);
    const auto& trail = env.trail(i);
    for (std::size_t k = 1; k < trail.size(); ++k) {
      cv::line(img, px(trail[k - 1]), px(trail[k]), colour, 1, cv::LINE_AA);
    }
    const sim::BodyState& b = w.body(i);
    const cv::Point c = px(b.position);
    const double h = sim::heading(b.rotation);
    const auto dir = [&](double angle, double length) {
      return c + cv::Point(static_cast<int>(length * std::cos(angle)),
                           static_cast<int>(-length * std::sin(angle)));
    };
    const int r = std::max(6, size / 60);
    switch (w.model().vehicles[static_cast<std::size_t>(i)].type) {
      case sim::VehicleType::MultiRotor:  // an X of four rotors
        for (int k = 0; k < 4; ++k) {
          const cv::Point tip = dir(h + std::numbers::pi / 4 + k * std::numbers::pi / 2, r);
          cv::line(img, c, tip, colour, 2, cv::LINE_AA);
          cv::circle(img, tip, r / 3, colour, 1, cv::LINE_AA);
        }
        break;
      case sim::VehicleType::Helicopter:  // a rotor disc and a tail boom
        cv::circle(img, c, r, colour, 2, cv::LINE_AA);
        cv::line(img, c, dir(h + std::numbers::pi, 1.6 * r), colour, 2, cv::LINE_AA);
        break;
      case sim::VehicleType::FixedWing: {  // a triangle pointing along the heading
        const cv::Point pts[] = {dir(h, 1.5 * r), dir(h + 2.5, r), dir(h - 2.5, r)};
        cv::fillConvexPoly(img, pts, 3, colour, cv::LINE_AA);
        break;
      }
    }
    cv::line(img, c, dir(h, 2 * r), kBlack, 1, cv::LINE_AA);  // heading
    // Energy bar under the vehicle; red when a crash ended the episode.
    const double e = w.energy_fraction(i);
    const cv::Point bar(c.x - r, c.y + r + 3);
    cv::rectangle(img, bar, bar + cv::Point(2 * r, 4), kBlack, 1);
    cv::rectangle(img, bar, bar + cv::Point(static_cast<int>(2 * r * e), 4),
                  w.crash(i) == sim::Crash::None ? kGoal : kPit, cv::FILLED);
  }
  char caption[64];
  std::snprintf(caption, sizeof caption, "t = %.0f s", w.time());
  text(img, caption, {5, size - 6}, 0.4, kBlack);
  return img;
}

}  // namespace

bool can_render(const Environment& wrapped) {
  const Environment& env = unwrap(wrapped);
  return dynamic_cast<const GridWorld*>(&env) || dynamic_cast<const Rendezvous*>(&env) ||
         dynamic_cast<const BlocksWorld*>(&env) || dynamic_cast<const CartPole*>(&env) ||
         dynamic_cast<const sim::UavTeam*>(&env);
}

cv::Mat render_frame(const Environment& wrapped, const FrameOptions& options) {
  const Environment& env = unwrap(wrapped);
  const int size = options.size;
  if (const auto* e = dynamic_cast<const GridWorld*>(&env)) return grid_world(*e, size);
  if (const auto* e = dynamic_cast<const Rendezvous*>(&env)) return rendezvous(*e, size);
  if (const auto* e = dynamic_cast<const BlocksWorld*>(&env)) return blocks_world(*e, size);
  if (const auto* e = dynamic_cast<const CartPole*>(&env)) return cart_pole(*e, size);
  if (const auto* e = dynamic_cast<const sim::UavTeam*>(&env)) return uav_team(*e, size);
  throw std::invalid_argument("no renderer for this environment");
}

}  // namespace marl::render
