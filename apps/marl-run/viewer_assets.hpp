#pragma once

#include <string_view>

namespace marl::app {

/// viewer/viewer.html: the page, with the placeholders the view command fills.
std::string_view viewer_html();
/// viewer/viewer.js.
std::string_view viewer_script();
/// three.js (build/three.min.js of the version pinned in viewer/package-lock.json).
std::string_view three_js();

}  // namespace marl::app
