#include "core/decorators.hpp"

namespace marl {

EnvironmentHooks& EnvironmentHooks::global() {
  static EnvironmentHooks hooks;
  return hooks;
}

bool EnvironmentHooks::add_decorator(EnvironmentDecorator decorator) {
  decorators_.push_back(std::move(decorator));
  return true;
}

bool EnvironmentHooks::set_video_recorder(VideoRecorderHook hook) {
  video_ = std::move(hook);
  return true;
}

bool EnvironmentHooks::set_video_check(std::function<std::string()> check) {
  video_check_ = std::move(check);
  return true;
}

bool EnvironmentHooks::set_trajectory_recorder(
    TrajectoryRecorderHook hook, std::function<std::string(const Environment&)> check) {
  trajectory_ = std::move(hook);
  trajectory_check_ = std::move(check);
  return true;
}

bool EnvironmentHooks::set_render_check(std::function<bool(const Environment&)> check) {
  render_check_ = std::move(check);
  return true;
}

std::unique_ptr<Environment> EnvironmentHooks::decorate(std::unique_ptr<Environment> env,
                                                        const SectionValues& sections) const {
  for (const EnvironmentDecorator& d : decorators_) {
    const auto it = sections.entries().find(d.section);
    if (it != sections.entries().end() && it->second.present)
      env = d.wrap(std::move(env), sections);
  }
  return env;
}

namespace {

std::vector<std::string> present_sections(const std::vector<EnvironmentDecorator>& decorators,
                                          const SectionValues& sections,
                                          bool EnvironmentDecorator::*flag) {
  std::vector<std::string> out;
  for (const EnvironmentDecorator& d : decorators) {
    const auto it = sections.entries().find(d.section);
    if (d.*flag && it != sections.entries().end() && it->second.present) {
      out.push_back(d.section);
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> EnvironmentHooks::state_sections(const SectionValues& sections) const {
  return present_sections(decorators_, sections, &EnvironmentDecorator::replaces_state);
}

std::vector<std::string> EnvironmentHooks::observation_sections(
    const SectionValues& sections) const {
  return present_sections(decorators_, sections, &EnvironmentDecorator::replaces_observations);
}

}  // namespace marl
