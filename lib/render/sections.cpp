// The render module's hooks into experiments: the `pixels:` section (rendered frames as the
// global state), the video recorder behind `evaluation.video` and `marl-run eval --video`, and
// the check that a domain can be drawn.
#include <ostream>

#include "core/config.hpp"
#include "core/decorators.hpp"
#include "core/error.hpp"
#include "render/pixels.hpp"
#include "render/video.hpp"

namespace marl::render {
namespace {

const Schema& pixels_schema() {
  static const Schema schema = [] {
    Schema s;
    s.integer("width", 32, "pixels").in_range(4, 1024);
    s.integer("height", 32, "pixels").in_range(4, 1024);
    s.choice("channels", "gray", {"gray", "rgb"}, "one gray channel, or three (B, G, R)");
    s.integer("render_size", 256, "the frame is drawn this large, then area-averaged down")
        .in_range(16, 4096);
    return s;
  }();
  return schema;
}

struct PixelsSection {
  PixelOptions options;
  Params params;
  SourceLocation where;
};

[[maybe_unused]] const bool registered_section = SectionRegistry::global().add(
    {"pixels", "rendered frames as the global state (observation option)",
     [](const ConfigDocument& doc, const YAML::Node& node, const std::string& path) -> std::any {
       Params p = doc.validate_section(node, path, pixels_schema());
       PixelsSection s;
       s.options.width = static_cast<int>(p.integer("width"));
       s.options.height = static_cast<int>(p.integer("height"));
       s.options.grayscale = p.string("channels") == "gray";
       s.options.render_size = static_cast<int>(p.integer("render_size"));
       if (s.options.render_size < std::max(s.options.width, s.options.height)) {
         p.fail("render_size", "must be at least the width and height");
       }
       s.where = p.section_where();
       s.params = std::move(p);
       return s;
     },
     [](YAML::Emitter& out, const std::any& value) {
       const auto& s = std::any_cast<const PixelsSection&>(value);
       out << YAML::BeginMap;
       for (const auto& e : s.params.entries()) {
         out << YAML::Key << e.name << YAML::Value << value_to_string(e.value);
       }
       out << YAML::EndMap;
     },
     [](std::ostream& out) {
       out << "pixels (replaces the global state with the rendered frame):\n";
       print_schema(out, pixels_schema(), "    ");
     }});

[[maybe_unused]] const bool registered_decorator = EnvironmentHooks::global().add_decorator(
    {"pixels", true,
     [](std::unique_ptr<Environment> env,
        const SectionValues& sections) -> std::unique_ptr<Environment> {
       const auto& s = sections.get<PixelsSection>("pixels");
       if (!can_render(*env)) {
         throw InputError(s.where, "pixels", "this environment has no renderer");
       }
       return std::make_unique<PixelObservation>(std::move(env), s.options);
     }});

[[maybe_unused]] const bool registered_video = EnvironmentHooks::global().set_video_recorder(
    [](Environment& env, const VideoRequest& request,
       const std::function<void(Environment&)>& play) {
      // Decision steps of the domains are seconds apart; 4 frames per second is watchable.
      VideoFile video(request.video, request.frame_size, 4.0);
      VideoRecorder recorder(env, video, FrameOptions{request.frame_size}, request.episodes);
      play(recorder);
      write_png(env, request.snapshot, FrameOptions{request.frame_size});
      video.close();
    });

[[maybe_unused]] const bool registered_check = EnvironmentHooks::global().set_render_check(
    [](const Environment& env) { return can_render(env); });

}  // namespace
}  // namespace marl::render
