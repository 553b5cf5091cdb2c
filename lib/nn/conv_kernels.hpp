#pragma once

#include <vector>

#include "nn/dense_kernels.hpp"

/// The products of a convolution layer without a patch matrix. im2col copies every input
/// element kernel^2 times into a matrix before one large product; for the small images and
/// kernels of RL (a few channels of 12 x 12, 3 x 3 kernels) the copy cost more than the product.
/// Here the product reads the image in place: patch element r of output position p is
/// image[offsets[r] + bases[p]], so a register tile of positions by filters (the filters along
/// Eigen's packets, every instruction-set level Eigen supports) broadcasts one image element
/// per position and step and never writes it anywhere.
///
/// Results are position-major (element (p, f) at p * fp + f, with fp the filters rounded up to
/// whole packets), the layout in which the filters of one position are one packet; the layer
/// transposes them to its channel-major output in one vectorised pass.
namespace marl::nn::kernels {

/// Where a convolution reads its patches: offsets per patch element (channel, kernel row,
/// kernel column) and bases per output position, into one channel-major image.
struct ConvIndex {
  std::vector<int> offsets;  ///< channels * kernel * kernel
  std::vector<int> bases;    ///< out_h * out_w
  /// A `kernel` x `kernel` window with `stride` over a channels x height x width image, without
  /// padding (a padded layer pads a copy of its input first).
  static ConvIndex of(int channels, int height, int width, int kernel, int stride);
  /// The same window over a position-major image (element (c, h, w) at (h * width + w) *
  /// channels + c); the patch elements keep their order, so the weights do not change.
  static ConvIndex position_major(int channels, int height, int width, int kernel, int stride);
  int patch() const { return static_cast<int>(offsets.size()); }
  int positions() const { return static_cast<int>(bases.size()); }
};

/// `count` (filters, channels) rounded up to whole packets of T.
template <class T>
Index whole_packets(Index count);

/// What correlate() applies as it stores: nothing, or the layer's ReLU or leaky ReLU (the
/// activation fused, as in the dense kernels; tanh and sigmoid are applied after).
enum class Finish { Store, Relu, LeakyRelu };

/// out (positions x fp, position-major) = the correlation of `image` with the filters in `wt`
/// (patch x fp, row-major: the filter-major weights of a layer with fp filters, which is how
/// a (filters x patch) column-major matrix lies in memory), plus `bias` (fp; none if null), then
/// `finish` (a leaky ReLU's `slope`).
template <class T>
void correlate(const ConvIndex& index, const T* image, const T* wt, const T* bias, Index fp, T* out,
               Finish finish = Finish::Store, T slope = T(0));

/// dwt (patch x fp, row-major) += the correlation of `image` with dz (positions x fp,
/// position-major): the weight gradient of one sample.
template <class T>
void add_weight_gradient(const ConvIndex& index, const T* image, const T* dz, Index fp, T* dwt);

/// Whether x[0..n) are all equal to x[0] (a NaN is equal to nothing).
template <class T>
bool all_equal(const T* x, Index n);

/// hwc (positions x cp, position-major) = chw (channels x positions, channel-major), the
/// channels past `channels` zero; and back. A whole-packet channel count transposes packets.
template <class T>
void to_position_major(const T* chw, Index channels, Index positions, Index cp, T* hwc);
template <class T>
void to_channel_major(const T* hwc, Index channels, Index positions, Index cp, T* chw);

/// out (out_h * out_w x cp) = the maximum of each size x size window, `stride` apart, of in
/// (height * width x cp), both position-major: every packet of channels at once; `first` (the
/// same shape) = which element of the window (row by row, as a T) holds its first maximum.
/// A window whose first element is NaN has that NaN as its maximum; a later NaN is passed over.
template <class T>
void max_pool(const T* in, Index cp, int height, int width, int size, int stride, T* out, T* first);

/// The input gradient of max_pool for windows that tile the input (stride = size, height and
/// width multiples of it), both position-major with cp channels: each input element is in one
/// window and gets that window's output gradient `dy` where `first` names it, else 0. Every
/// element of dx (height * width x cp) is written once, a packet of channels at a time.
template <class T>
void max_pool_tiled_gradient(const T* dy, const T* first, Index cp, int height, int width, int size,
                             T* dx);

}  // namespace marl::nn::kernels
