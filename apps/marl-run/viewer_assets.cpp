// The viewer's page, its script and three.js, built into marl-run (the paths come from CMake,
// which checks that set-up installed the pinned three.js), so that `marl-run view` works
// wherever the binary is.
#include "viewer_assets.hpp"

#define MARL_EMBED(name, path)                                            \
  __asm__(".section .rodata\n.balign 16\n.global " #name "_begin\n" #name \
          "_begin:\n.incbin \"" path "\"\n.global " #name "_end\n" #name  \
          "_end:\n.byte 0\n.previous\n");                                 \
  extern "C" const char name##_begin[];                                   \
  extern "C" const char name##_end[]

MARL_EMBED(marl_viewer_html, MARL_VIEWER_HTML);
MARL_EMBED(marl_viewer_js, MARL_VIEWER_JS);
MARL_EMBED(marl_three_js, MARL_THREE_JS);

namespace marl::app {

std::string_view viewer_html() {
  return {marl_viewer_html_begin, marl_viewer_html_end};
}
std::string_view viewer_script() {
  return {marl_viewer_js_begin, marl_viewer_js_end};
}
std::string_view three_js() {
  return {marl_three_js_begin, marl_three_js_end};
}

}  // namespace marl::app
