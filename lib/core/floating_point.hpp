#pragma once

namespace marl {

/// Sets flush-to-zero and denormals-are-zero for the calling thread (x86 SSE control register;
/// a no-op elsewhere). Training produces denormal numbers as a matter of course (Adam's second
/// moments of rarely-used weights decay geometrically, gradients vanish), and arithmetic on them
/// is tens of times slower. marl-run calls this at start-up, as most deep-learning frameworks do;
/// results stay deterministic, but can differ in the last bits from a run without it.
void flush_denormals_to_zero();

}  // namespace marl
