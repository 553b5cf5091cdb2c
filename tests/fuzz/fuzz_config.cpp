// The config front door: YAML parsing, command-line overrides and the validation of every
// section against the registered components' key tables. Lines "#= key.path=value" at the top
// of an input are applied as overrides. Any input must end in a config or in an InputError;
// anything else (a crash, another exception, a sanitizer report) is a bug.
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/experiment.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = marl::fuzz::as_text(data, size);
  try {
    // Paths in a config are relative to its folder: the shipped configs' folder, so that the
    // seed corpus (configs/) finds its maps and game files.
    marl::ConfigDocument doc =
        marl::ConfigDocument::from_string(text, "fuzz.yaml", MARL_SOURCE_DIR "/configs");
    std::size_t at = 0;
    while (text.substr(at).starts_with("#= ")) {
      const std::size_t end = text.find('\n', at);
      doc.apply_override(text.substr(at + 3, end == std::string_view::npos ? end : end - at - 3));
      if (end == std::string_view::npos) break;
      at = end + 1;
    }
    const marl::ExperimentSpec spec = marl::resolve_experiment(doc, "fuzz");
    (void)spec.resolved_yaml();
  } catch (const marl::InputError&) {
  }
  return 0;
}
