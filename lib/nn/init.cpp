#include <cmath>

#include "nn/layer.hpp"

namespace marl::nn {

template <class T>
void init_weights(InitScheme scheme, int fan_in, int fan_out, T* weights, std::size_t count,
                  Rng& rng) {
  const double in = fan_in, out = fan_out;
  switch (scheme) {
    case InitScheme::XavierUniform: {
      const double a = std::sqrt(6.0 / (in + out));
      for (std::size_t i = 0; i < count; ++i) weights[i] = T((2 * rng.uniform() - 1) * a);
      return;
    }
    case InitScheme::XavierNormal: {
      const double sd = std::sqrt(2.0 / (in + out));
      for (std::size_t i = 0; i < count; ++i) weights[i] = T(rng.normal() * sd);
      return;
    }
    case InitScheme::HeUniform: {
      const double a = std::sqrt(6.0 / in);
      for (std::size_t i = 0; i < count; ++i) weights[i] = T((2 * rng.uniform() - 1) * a);
      return;
    }
    case InitScheme::HeNormal: {
      const double sd = std::sqrt(2.0 / in);
      for (std::size_t i = 0; i < count; ++i) weights[i] = T(rng.normal() * sd);
      return;
    }
  }
}

template void init_weights<float>(InitScheme, int, int, float*, std::size_t, Rng&);
template void init_weights<double>(InitScheme, int, int, double*, std::size_t, Rng&);

}  // namespace marl::nn
