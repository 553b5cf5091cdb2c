#pragma once

namespace marl {

/// Sets flush-to-zero and denormals-are-zero for the calling thread (x86 SSE control register;
/// a no-op elsewhere). Training produces denormal numbers as a matter of course (Adam's second
/// moments of rarely-used weights decay geometrically, gradients vanish), and arithmetic on them
/// is tens of times slower. marl-run calls this at start-up, as most deep-learning frameworks do;
/// results stay deterministic, but can differ in the last bits from a run without it.
void flush_denormals_to_zero();
/// The calling thread's floating-point control word (x86: MXCSR; 0 elsewhere), so that a host
/// (the Python module) can run marl-run's code in marl-run's mode and give its own back.
unsigned floating_point_mode();
/// Restores a control word that floating_point_mode() returned.
void set_floating_point_mode(unsigned mode);

}  // namespace marl
