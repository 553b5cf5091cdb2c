#pragma once

#include <string_view>

namespace marl {

/// The project version, "0.1.0".
std::string_view version();
/// `git describe --always --dirty` of the tree the binary was built from, or "unknown".
std::string_view source_commit();

}  // namespace marl
