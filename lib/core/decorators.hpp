#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/sections.hpp"

namespace marl {

/// Hooks through which a higher module (render) changes how experiments see environments, while
/// core stays free of it: environment decorators, applied when their config section is present
/// (`pixels:` swaps the global state for rendered frames), and the video recorder used by
/// `evaluation.video` and `marl-run eval --video`. Filled during static initialisation like the
/// registries.
struct EnvironmentDecorator {
  std::string section;          ///< the config section whose presence applies the decorator
  bool replaces_state = false;  ///< only algorithms that read Environment::state() see it
  /// Only algorithms that read Environment::observe() see it.
  bool replaces_observations = false;
  std::function<std::unique_ptr<Environment>(std::unique_ptr<Environment>, const SectionValues&)>
      wrap;  ///< wraps the environment
};

/// Where and how a video of the saved policy is written.
struct VideoRequest {
  std::filesystem::path video;     ///< the .avi to write
  std::filesystem::path snapshot;  ///< a .png of the last recorded frame
  int frame_size = 480;            ///< frame width and height, pixels
  int episodes = 1;                ///< episodes in the video
};

/// Plays `play` on an environment that records the first request.episodes episodes.
using VideoRecorderHook = std::function<void(Environment& env, const VideoRequest& request,
                                             const std::function<void(Environment&)>& play)>;

/// Where and how the flight of the saved policy is recorded (evaluation.trajectory).
struct TrajectoryRequest {
  std::filesystem::path file;  ///< the .jsonl to write
  double rate_hz = 10;         ///< samples per second of simulated time
  int episodes = 1;            ///< episodes recorded
  std::string label;           ///< what the policy is, for the viewer ("vdn, seed 0")
};

/// Plays `play` on an environment that records the first request.episodes episodes.
using TrajectoryRecorderHook =
    std::function<void(Environment& env, const TrajectoryRequest& request,
                       const std::function<void(Environment&)>& play)>;

/// The process-wide hooks that the render module fills during static initialisation: environment
/// decorators by section, the video recorder and the render check.
class EnvironmentHooks {
 public:
  /// The process-wide hooks.
  static EnvironmentHooks& global();

  /// Registers a decorator (one per section).
  bool add_decorator(EnvironmentDecorator decorator);
  /// Sets the one video recorder.
  bool set_video_recorder(VideoRecorderHook hook);
  /// Can this environment be drawn (the recorder refuses otherwise)?
  bool set_render_check(std::function<bool(const Environment&)> check);
  /// Why videos cannot be written in this process ("" when they can), asked before a run that
  /// records one starts.
  bool set_video_check(std::function<std::string()> check);
  /// Sets the one trajectory recorder (the sim module's), with what it says of an environment
  /// it cannot record ("" for one it can).
  bool set_trajectory_recorder(TrajectoryRecorderHook hook,
                               std::function<std::string(const Environment&)> check);

  /// The environment with every decorator whose section is present applied (marking it used).
  std::unique_ptr<Environment> decorate(std::unique_ptr<Environment> env,
                                        const SectionValues& sections) const;
  /// The present sections whose decorators replace the global state.
  std::vector<std::string> state_sections(const SectionValues& sections) const;
  /// The present sections whose decorators replace the agents' observations.
  std::vector<std::string> observation_sections(const SectionValues& sections) const;
  /// The video recorder (empty in a build without one).
  const VideoRecorderHook& video_recorder() const { return video_; }
  /// Whether the environment can be drawn.
  bool can_render(const Environment& env) const { return render_check_ && render_check_(env); }
  /// Why videos cannot be written ("" when they can).
  std::string video_unavailable() const { return video_check_ ? video_check_() : std::string(); }
  /// The trajectory recorder (empty in a build without one).
  const TrajectoryRecorderHook& trajectory_recorder() const { return trajectory_; }
  /// Why `env`'s flight cannot be recorded ("" when it can).
  std::string trajectory_unavailable(const Environment& env) const {
    return trajectory_check_ ? trajectory_check_(env) : "this build records no trajectories";
  }

 private:
  std::vector<EnvironmentDecorator> decorators_;
  VideoRecorderHook video_;
  std::function<bool(const Environment&)> render_check_;
  std::function<std::string()> video_check_;
  TrajectoryRecorderHook trajectory_;
  std::function<std::string(const Environment&)> trajectory_check_;
};

}  // namespace marl
