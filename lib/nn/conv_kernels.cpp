#include "nn/conv_kernels.hpp"

#include <algorithm>

#include "nn/packets.hpp"

namespace marl::nn::kernels {

namespace {

using namespace packets;

// Accumulators a tile may hold, leaving registers for the weights and the broadcast.
constexpr int kAccumulators = kVectorRegisters >= 32 ? 24 : 12;
// Entries (output positions, or patch elements) per tile: one broadcast of the image each per
// step, one pointer each.
constexpr int kTilePositions = 8;

constexpr int tile_positions(int filter_packets) {
  return std::min(kTilePositions, kAccumulators / filter_packets);
}

// Both products are one tile: out(j.., f..) (op)= sum_s image[outer[j] + inner[s]] rows(s, f..)
// for NR entries j of `outer` and FP packets of filters from f, rows (count x fp) row-major.
// The correlation has outer = the positions' bases, inner = the patch's offsets and rows = the
// weights, starting from the bias; the weight gradient has outer = the offsets, inner = the
// bases and rows = the output gradient, adding to out. The rows of a step are FP packet loads
// shared by the NR entries; the image element of each entry is one broadcast shared by the FP
// packets.
// The store applies `store`'s activation: the same packet operations as the layer's
// apply_activation (Eigen's array max, and select on v > 0), so the same bytes.
template <Finish E, class P>
EIGEN_ALWAYS_INLINE P finish(const P& v, const P& slope) {
  if constexpr (E == Finish::Relu) return ei::pmax(v, ei::pset1<P>(0));
  if constexpr (E == Finish::LeakyRelu) {
    return ei::pselect(ei::pcmp_lt(ei::pset1<P>(0), v), v, ei::pmul(v, slope));
  }
  return v;
}

template <Finish E, int FP, int NR, class T>
EIGEN_ALWAYS_INLINE void tile(const int* outer, const int* inner, int count, const T* image,
                              const T* rows, const T* bias, bool accumulate, Index fp, Index f,
                              T* out, T slope) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  const T* at[NR];
  for (int q = 0; q < NR; ++q) at[q] = image + outer[q];
  P acc[NR][FP];
  for (int u = 0; u < FP; ++u) {
    const P init = bias ? ei::ploadu<P>(bias + f + u * L) : ei::pset1<P>(T(0));
    for (int q = 0; q < NR; ++q) {
      acc[q][u] = accumulate ? ei::ploadu<P>(out + q * fp + f + u * L) : init;
    }
  }
  // No pointer into rows before the first: with every channel folded away there are none.
  for (int s = 0; s < count; ++s) {
    const T* row = rows + s * fp + f;
    P rv[FP];
    for (int u = 0; u < FP; ++u) rv[u] = ei::ploadu<P>(row + u * L);
    const int o = inner[s];
    for (int q = 0; q < NR; ++q) {
      const P x = ei::pset1<P>(at[q][o]);
      for (int u = 0; u < FP; ++u) acc[q][u] = ei::pmadd(rv[u], x, acc[q][u]);
    }
  }
  const P slopes = ei::pset1<P>(slope);
  for (int q = 0; q < NR; ++q) {
    for (int u = 0; u < FP; ++u)
      ei::pstoreu(out + q * fp + f + u * L, finish<E>(acc[q][u], slopes));
  }
}

// The tiles over all of `outer` (its entries' rows of out), NR entries at a time.
template <Finish E, int FP, class T>
void tiles(const std::vector<int>& outer, const std::vector<int>& inner, const T* image,
           const T* rows, const T* bias, bool accumulate, Index fp, Index f, T* out, T slope) {
  constexpr int NR = tile_positions(FP);
  const auto count = static_cast<int>(inner.size()), entries = static_cast<int>(outer.size());
  int j = 0;
  for (; j + NR <= entries; j += NR) {
    tile<E, FP, NR>(outer.data() + j, inner.data(), count, image, rows, bias, accumulate, fp, f,
                    out + j * fp, slope);
  }
  for (; j < entries; ++j) {
    tile<E, FP, 1>(outer.data() + j, inner.data(), count, image, rows, bias, accumulate, fp, f,
                   out + j * fp, slope);
  }
}

// Calls kernel<FP>(f) over the filters' packets, up to four at a time.
template <class T, class Kernel>
void by_filter_packets(Index fp, Kernel&& kernel) {
  constexpr Index L = kLanes<T>;
  for (Index f = 0; f < fp;) {
    const Index left = (fp - f) / L;
    if (left >= 4) {
      kernel.template operator()<4>(f);
      f += 4 * L;
    } else if (left == 3) {
      kernel.template operator()<3>(f);
      f += 3 * L;
    } else if (left == 2) {
      kernel.template operator()<2>(f);
      f += 2 * L;
    } else {
      kernel.template operator()<1>(f);
      f += L;
    }
  }
}

}  // namespace

namespace {

// The window's patch offsets (channel, kernel row, kernel column) and its positions' bases,
// with element (c, h, w) of the image at at(c, h, w).
template <class At>
ConvIndex index_of(int channels, int height, int width, int kernel, int stride, At at) {
  ConvIndex index;
  for (int c = 0; c < channels; ++c) {
    for (int ki = 0; ki < kernel; ++ki) {
      for (int kj = 0; kj < kernel; ++kj) index.offsets.push_back(at(c, ki, kj));
    }
  }
  const int out_h = (height - kernel) / stride + 1, out_w = (width - kernel) / stride + 1;
  for (int oh = 0; oh < out_h; ++oh) {
    for (int ow = 0; ow < out_w; ++ow) index.bases.push_back(at(0, oh * stride, ow * stride));
  }
  return index;
}

}  // namespace

ConvIndex ConvIndex::of(int channels, int height, int width, int kernel, int stride) {
  return index_of(channels, height, width, kernel, stride,
                  [&](int c, int h, int w) { return (c * height + h) * width + w; });
}

ConvIndex ConvIndex::position_major(int channels, int height, int width, int kernel, int stride) {
  return index_of(channels, height, width, kernel, stride,
                  [&](int c, int h, int w) { return (h * width + w) * channels + c; });
}

template <class T>
Index whole_packets(Index count) {
  constexpr Index L = kLanes<T>;
  return (count + L - 1) / L * L;
}

template <class T>
void correlate(const ConvIndex& index, const T* image, const T* wt, const T* bias, Index fp, T* out,
               Finish finish, T slope) {
  by_filter_packets<T>(fp, [&]<int FP>(Index f) {
    const auto& b = index.bases;
    const auto& o = index.offsets;
    if (finish == Finish::Relu) {
      tiles<Finish::Relu, FP>(b, o, image, wt, bias, false, fp, f, out, slope);
    } else if (finish == Finish::LeakyRelu) {
      tiles<Finish::LeakyRelu, FP>(b, o, image, wt, bias, false, fp, f, out, slope);
    } else {
      tiles<Finish::Store, FP>(b, o, image, wt, bias, false, fp, f, out, slope);
    }
  });
}

template <class T>
void add_weight_gradient(const ConvIndex& index, const T* image, const T* dz, Index fp, T* dwt) {
  by_filter_packets<T>(fp, [&]<int FP>(Index f) {
    tiles<Finish::Store, FP>(index.offsets, index.bases, image, dz, static_cast<const T*>(nullptr),
                             true, fp, f, dwt, T(0));
  });
}

template <class T>
bool all_equal(const T* x, Index n) {
  const T v = x[0];
  // An or-reduction of comparisons, which the compiler vectorises, a block at a time so a
  // varying image is told early.
  for (Index i = 0; i < n; i += 64) {
    unsigned differ = 0;
    for (Index j = i, end = std::min(n, i + 64); j < end; ++j) differ |= x[j] != v;
    if (differ) return false;
  }
  return true;
}

template <class T>
void to_position_major(const T* chw, Index channels, Index positions, Index cp, T* hwc) {
  // chw is a positions x channels column-major matrix; its transpose is position-major.
  if (cp == channels) return transpose(chw, positions, channels, hwc);
  for (Index p = 0; p < positions; ++p) {
    for (Index c = 0; c < channels; ++c) hwc[p * cp + c] = chw[c * positions + p];
    for (Index c = channels; c < cp; ++c) hwc[p * cp + c] = T(0);
  }
}

template <class T>
void to_channel_major(const T* hwc, Index channels, Index positions, Index cp, T* chw) {
  if (cp == channels) return transpose(hwc, channels, positions, chw);
  for (Index c = 0; c < channels; ++c) {
    for (Index p = 0; p < positions; ++p) chw[c * positions + p] = hwc[p * cp + c];
  }
}

template <class T>
void max_pool(const T* in, Index cp, int height, int width, int size, int stride, T* out,
              T* first) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  const int out_h = (height - size) / stride + 1, out_w = (width - size) / stride + 1;
  for (int oh = 0; oh < out_h; ++oh) {
    for (int ow = 0; ow < out_w; ++ow, out += cp, first += cp) {
      const T* corner = in + (oh * stride * width + ow * stride) * cp;
      for (Index c = 0; c < cp; c += L) {
        P best = ei::ploadu<P>(corner + c);
        P at = ei::pset1<P>(T(0));
        for (int e = 1; e < size * size; ++e) {
          const P v = ei::ploadu<P>(corner + ((e / size) * width + e % size) * cp + c);
          // Strictly larger (false for a NaN on either side): ties keep the first.
          const P larger = ei::pcmp_lt(best, v);
          best = ei::pselect(larger, v, best);
          at = ei::pselect(larger, ei::pset1<P>(static_cast<T>(e)), at);
        }
        ei::pstoreu(out + c, best);
        ei::pstoreu(first + c, at);
      }
    }
  }
}

template <class T>
void max_pool_tiled_gradient(const T* dy, const T* first, Index cp, int height, int width, int size,
                             T* dx) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  const int out_h = height / size, out_w = width / size;
  const P zero = ei::pset1<P>(T(0));
  for (int oh = 0; oh < out_h; ++oh) {
    for (int ow = 0; ow < out_w; ++ow, dy += cp, first += cp) {
      T* corner = dx + (oh * width + ow) * size * cp;
      for (Index c = 0; c < cp; c += L) {
        const P g = ei::ploadu<P>(dy + c), at = ei::ploadu<P>(first + c);
        for (int e = 0; e < size * size; ++e) {
          const P mine = ei::pcmp_eq(at, ei::pset1<P>(static_cast<T>(e)));
          ei::pstoreu(corner + ((e / size) * width + e % size) * cp + c,
                      ei::pselect(mine, g, zero));
        }
      }
    }
  }
}

#define MARL_CONV_KERNELS(T)                                                                    \
  template Index whole_packets<T>(Index);                                                       \
  template void correlate<T>(const ConvIndex&, const T*, const T*, const T*, Index, T*, Finish, \
                             T);                                                                \
  template void add_weight_gradient<T>(const ConvIndex&, const T*, const T*, Index, T*);        \
  template bool all_equal<T>(const T*, Index);                                                  \
  template void to_position_major<T>(const T*, Index, Index, Index, T*);                        \
  template void to_channel_major<T>(const T*, Index, Index, Index, T*);                         \
  template void max_pool<T>(const T*, Index, int, int, int, int, T*, T*);                       \
  template void max_pool_tiled_gradient<T>(const T*, const T*, Index, int, int, int, T*);
MARL_CONV_KERNELS(float)
MARL_CONV_KERNELS(double)
#undef MARL_CONV_KERNELS

}  // namespace marl::nn::kernels
