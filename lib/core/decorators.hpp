#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/sections.hpp"

namespace marl {

// Hooks through which a higher module (render) changes how experiments see environments, while
// core stays free of it: environment decorators, applied when their config section is present
// (`pixels:` swaps the global state for rendered frames), and the video recorder used by
// `evaluation.video` and `marl-run eval --video`. Filled during static initialisation like the
// registries.
struct EnvironmentDecorator {
  std::string section;
  bool replaces_state = false;  // only algorithms that read Environment::state() see it
  std::function<std::unique_ptr<Environment>(std::unique_ptr<Environment>, const SectionValues&)>
      wrap;
};

struct VideoRequest {
  std::filesystem::path video;     // the .avi to write
  std::filesystem::path snapshot;  // a .png of the last recorded frame
  int frame_size = 480;
  int episodes = 1;
};

// Plays `play` on an environment that records the first request.episodes episodes.
using VideoRecorderHook = std::function<void(Environment& env, const VideoRequest& request,
                                             const std::function<void(Environment&)>& play)>;

class EnvironmentHooks {
 public:
  static EnvironmentHooks& global();

  bool add_decorator(EnvironmentDecorator decorator);
  bool set_video_recorder(VideoRecorderHook hook);
  // Can this environment be drawn (the recorder refuses otherwise)?
  bool set_render_check(std::function<bool(const Environment&)> check);

  // The environment with every decorator whose section is present applied (marking it used).
  std::unique_ptr<Environment> decorate(std::unique_ptr<Environment> env,
                                        const SectionValues& sections) const;
  // The present sections whose decorators replace the global state.
  std::vector<std::string> state_sections(const SectionValues& sections) const;
  const VideoRecorderHook& video_recorder() const { return video_; }
  bool can_render(const Environment& env) const { return render_check_ && render_check_(env); }

 private:
  std::vector<EnvironmentDecorator> decorators_;
  VideoRecorderHook video_;
  std::function<bool(const Environment&)> render_check_;
};

}  // namespace marl
