#pragma once

#include <memory>

#include "core/environment_wrapper.hpp"

namespace marl::render {

/// The innermost environment below any wrappers.
const Environment& unwrap(const Environment& env);

}  // namespace marl::render
