#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "render/drawing.hpp"
#include "render/frame.hpp"
#include "sim/attitude.hpp"
#include "sim/uav_team.hpp"

namespace marl::render {
namespace {

// The top-down icon of a vehicle at `c`, heading h (rad, counter-clockwise from east), size r.
using VehicleIcon = void (*)(cv::Mat& img, cv::Point c, double h, int r, cv::Scalar colour);

cv::Point towards(cv::Point c, double angle, double length) {
  return c + cv::Point(static_cast<int>(length * std::cos(angle)),
                       static_cast<int>(-length * std::sin(angle)));
}

// One icon per vehicle kind; a kind without one is drawn as a dot.
const std::map<std::string, VehicleIcon>& vehicle_icons() {
  static const std::map<std::string, VehicleIcon> icons = {
      {"multirotor",  // an X of four rotors
       [](cv::Mat& img, cv::Point c, double h, int r, cv::Scalar colour) {
         for (int k = 0; k < 4; ++k) {
           const cv::Point tip = towards(c, h + std::numbers::pi / 4 + k * std::numbers::pi / 2, r);
           cv::line(img, c, tip, colour, 2, cv::LINE_AA);
           cv::circle(img, tip, r / 3, colour, 1, cv::LINE_AA);
         }
       }},
      {"helicopter",  // a rotor disc and a tail boom
       [](cv::Mat& img, cv::Point c, double h, int r, cv::Scalar colour) {
         cv::circle(img, c, r, colour, 2, cv::LINE_AA);
         cv::line(img, c, towards(c, h + std::numbers::pi, 1.6 * r), colour, 2, cv::LINE_AA);
       }},
      {"fixed_wing",  // a triangle pointing along the heading
       [](cv::Mat& img, cv::Point c, double h, int r, cv::Scalar colour) {
         const cv::Point pts[] = {towards(c, h, 1.5 * r), towards(c, h + 2.5, r),
                                  towards(c, h - 2.5, r)};
         cv::fillConvexPoly(img, pts, 3, colour, cv::LINE_AA);
       }},
  };
  return icons;
}

void draw_vehicle_icon(const std::string& kind, cv::Mat& img, cv::Point c, double h, int r,
                       cv::Scalar colour) {
  const auto it = vehicle_icons().find(kind);
  if (it != vehicle_icons().end()) {
    it->second(img, c, h, r, colour);
  } else {
    cv::circle(img, c, r / 2, colour, cv::FILLED, cv::LINE_AA);
  }
}

// A cell's colour by its age: white when fresh, red at `full_age` (every cell unseen for one
// decision each) and beyond.
cv::Scalar age_shade(double age, double full_age) {
  const double a = std::min(1.0, age / full_age);
  return cv::Scalar(255 * (1 - a), 255 * (1 - 0.8 * a), 255);
}

double full_age(const sim::UavTeam& env) {
  return env.model().def().decision_seconds * env.model().num_cells();
}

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
  const auto shade = [oldest = full_age(env)](double age) { return age_shade(age, oldest); };
  // Where beliefs can differ from the truth, each cell's bottom strip shows them: one square
  // per vehicle, in the vehicle's colour's order, shaded by the age it believes.
  const bool beliefs = d.communication == sim::Communication::Range || d.comm_drop > 0;
  const int n = env.num_agents();
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      const cv::Point top_left = px(sim::Vec3(c * d.cell_size, (r + 1) * d.cell_size, 0));
      const cv::Point bottom_right = px(sim::Vec3((c + 1) * d.cell_size, r * d.cell_size, 0));
      cv::rectangle(img, top_left, bottom_right, shade(env.age(r, c)), cv::FILLED);
      if (beliefs) {
        const int width = bottom_right.x - top_left.x;
        const int side = std::max(2, width / (n + 1));
        for (int i = 0; i < n; ++i) {
          const cv::Point corner(top_left.x + 1 + i * side, bottom_right.y - side - 1);
          cv::rectangle(img, corner, corner + cv::Point(side - 1, side - 1),
                        shade(env.belief(i, r, c)), cv::FILLED);
          cv::rectangle(img, corner, corner + cv::Point(side - 1, side - 1), agent_colour(i), 1);
        }
      }
      cv::rectangle(img, top_left, bottom_right, kGrid, 1);
    }
  }
  const sim::Vec3 base = env.model().team()->base;
  const int base_px = std::max(4, static_cast<int>(env.model().team()->base_radius * scale));
  cv::rectangle(img, px(base) - cv::Point(base_px, base_px), px(base) + cv::Point(base_px, base_px),
                kGoal, 2);
  const sim::World& w = env.world();
  // Links: each linked vehicle to the base in range, and every pair in range that heard each
  // other at the last exchange.
  if (d.communication == sim::Communication::Range) {
    for (int i = 0; i < w.size(); ++i) {
      const sim::Vec3& p = w.body(i).position;
      if (env.linked(i) && (p - base).norm() <= d.comm_range) {
        cv::line(img, px(p), px(base), kGoal, 1, cv::LINE_AA);
      }
      for (int j = i + 1; j < w.size(); ++j) {
        if (env.hears(i, j) && (p - w.body(j).position).norm() <= d.comm_range) {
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
    const int r = std::max(6, size / 60);
    draw_vehicle_icon(w.model().vehicles[static_cast<std::size_t>(i)]->kind(), img, c, h, r,
                      colour);
    cv::line(img, c, towards(c, h, 2 * r), kBlack, 1, cv::LINE_AA);  // heading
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

// For a person watching: the age colour scale in the top margin (right), and in the bottom one
// each vehicle's colour with its index and kind (the index alone where the names do not fit).
void annotate_uav_team(const sim::UavTeam& env, cv::Mat& img) {
  const int size = img.cols;
  if (size / 20 < kAnnotationMargin) return;
  const double scale = kAnnotationScale;
  const auto width = [&](const std::string& s) {
    int baseline = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  };
  const double oldest = full_age(env);
  char label[32];
  std::snprintf(label, sizeof label, "%.0f s", oldest);
  const int baseline = size / 20 - 4, height = 5, top = baseline - height;  // room for a "g"
  const int bar = std::max(30, size / 8);
  int x = size - 5 - width(label);
  text(img, label, {x, baseline}, scale, kBlack);
  x -= bar + 4;
  for (int k = 0; k < bar; ++k) {
    cv::line(img, {x + k, top}, {x + k, top + height},
             age_shade(oldest * k / std::max(1, bar - 1), oldest));
  }
  cv::rectangle(img, {x - 1, top - 1}, {x + bar, top + height + 1}, kGrid, 1);
  text(img, "age 0 s", {x - 4 - width("age 0 s"), baseline}, scale, kBlack);

  const sim::World& w = env.world();
  const int n = w.size();
  std::vector<std::string> names;
  int total = 0;
  for (int i = 0; i < n; ++i) {
    names.push_back(std::to_string(i) + " " +
                    w.model().vehicles[static_cast<std::size_t>(i)]->kind());
    total += width(names.back()) + 16;
  }
  int at = 5 + width("t = 00000 s") + 8;
  const bool short_names = at + total > size - 5;
  const int y = size - 3;
  for (int i = 0; i < n; ++i) {
    const std::string name = short_names ? std::to_string(i) : names[static_cast<std::size_t>(i)];
    cv::rectangle(img, {at, y - 6}, {at + 6, y}, agent_colour(i), cv::FILLED);
    text(img, name, {at + 10, y}, scale, kBlack);
    at += 10 + width(name) + 6;
  }
}

[[maybe_unused]] const bool registered = DrawerRegistry::global().add(
    drawer_for<sim::UavTeam>("uav_team", &uav_team, &annotate_uav_team));

}  // namespace
}  // namespace marl::render
