#pragma once

#include <string_view>

namespace marl {

std::string_view version();
// `git describe --always --dirty` of the tree the binary was built from, or "unknown".
std::string_view source_commit();

}  // namespace marl
