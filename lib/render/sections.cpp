// The render module's hooks into experiments: the `pixels:` section (rendered frames as the
// global state), the video recorder behind `evaluation.video` and `marl-run eval --video`, and
// the check that a domain can be drawn.
#include <algorithm>
#include <ostream>

#include "core/config.hpp"
#include "core/decorators.hpp"
#include "core/error.hpp"
#include "render/media.hpp"
#include "render/pixels.hpp"
#include "render/video.hpp"

namespace marl::render {
namespace {

const Fields<PixelOptions>& pixels_fields() {
  static const Fields<PixelOptions> fields = [] {
    Fields<PixelOptions> f;
    f.add("width", &PixelOptions::width, "pixels").in_range(4, 1024);
    f.add("height", &PixelOptions::height, "pixels").in_range(4, 1024);
    f.choice("channels", &PixelOptions::grayscale, {{"gray", true}, {"rgb", false}},
             "one gray channel, or three (B, G, R)");
    f.add("render_size", &PixelOptions::render_size,
          "the frame is drawn this large, then area-averaged down")
        .in_range(16, 4096);
    f.check([](const PixelOptions& o, const Params& p) {
      if (o.render_size < std::max(o.width, o.height)) {
        p.fail("render_size", "must be at least the width and height");
      }
    });
    return f;
  }();
  return fields;
}

[[maybe_unused]] const bool registered_section = SectionRegistry::global().add(
    table_section("pixels", "rendered frames as the global state (observation option)",
                  "pixels (replaces the global state with the rendered frame)", pixels_fields()));

[[maybe_unused]] const bool registered_decorator = EnvironmentHooks::global().add_decorator(
    {"pixels", true, false,
     [](std::unique_ptr<Environment> env,
        const SectionValues& sections) -> std::unique_ptr<Environment> {
       const auto& options = sections.get<PixelOptions>("pixels");
       if (!can_render(*env)) {
         throw InputError(sections.where("pixels"), "pixels", "this environment has no renderer");
       }
       return std::make_unique<PixelObservation>(std::move(env), options);
     }});

[[maybe_unused]] const bool registered_video = EnvironmentHooks::global().set_video_recorder(
    [](Environment& env, const VideoRequest& request,
       const std::function<void(Environment&)>& play) {
      // Decision steps of the domains are seconds apart; 4 frames per second is watchable.
      VideoFile video(request.video, request.frame_size, 4.0);
      VideoRecorder recorder(env, video, FrameOptions{request.frame_size}, request.episodes);
      play(recorder);
      write_png(env, request.snapshot, recorder.annotated());
      video.close();
    });

[[maybe_unused]] const bool registered_check = EnvironmentHooks::global().set_render_check(
    [](const Environment& env) { return can_render(env); });

[[maybe_unused]] const bool registered_video_check =
    EnvironmentHooks::global().set_video_check(&media_unavailable);

}  // namespace
}  // namespace marl::render
