#pragma once

#include <string>
#include <vector>

namespace marl::app {

/// `marl-run view RUN_DIR [RUN_DIR ...] [--out FILE.html]`: one HTML file holding the 3-D
/// viewer, three.js and the runs' trajectories (recorded first where a run has none), which a
/// browser opens from file:// with nothing to fetch. Prints where it is; returns the exit code.
int view(const std::vector<std::string>& args);

}  // namespace marl::app
