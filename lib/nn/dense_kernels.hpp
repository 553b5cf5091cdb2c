#pragma once

#include <vector>

#include "nn/activation.hpp"

/// The three products of a dense layer, for the sizes of the networks RL uses (a few hundred
/// units, minibatches of tens). Eigen's general product packs both factors into blocks before
/// every product, which pays for itself on large matrices and is a third of the time of a
/// 64 x 64 by 64 x 32 one; these kernels read the column-major factors in place, keep a tile
/// of the result in registers (Eigen's packets, so every instruction-set level Eigen supports),
/// and fuse the bias and a piecewise-linear activation into the store. Larger layers go to
/// Eigen. Matrices are column-major: element (r, c) of one with leading dimension ld is
/// p[r + c * ld].
namespace marl::nn::kernels {

using Index = Eigen::Index;
/// Room for a transposed W, aligned as Eigen aligns matrices: a packet load across two cache
/// lines costs twice one within a line.
template <class T>
using Scratch = std::vector<T, Eigen::aligned_allocator<T>>;

/// y (m x n, leading dimension ldy) = f(W x + b), with W (m x k, leading dimension m) followed
/// in memory by its bias b (m), as a dense layer stores them, and x (k x n, ldx). `scratch`
/// holds a transposed W when m is below one packet.
template <class T>
void dense_forward(const T* w, Index m, Index k, const T* x, Index ldx, Index n, T* y, Index ldy,
                   Activation f, T leaky_slope, Scratch<T>& scratch);

/// dw (m x k, leading dimension m) += dy x^T, with dy (m x n, lddy) and x (k x n, ldx).
template <class T>
void add_outer_products(const T* dy, Index lddy, Index m, const T* x, Index ldx, Index k, Index n,
                        T* dw);

/// dx (k x n, lddx) = W^T dy, with W (m x k, leading dimension m) and dy (m x n, lddy).
template <class T>
void transposed_product(const T* w, Index m, Index k, const T* dy, Index lddy, Index n, T* dx,
                        Index lddx, Scratch<T>& scratch);

/// out (cols x rows, column-major) = a^T for a (rows x cols, column-major), a square of packets
/// at a time (Eigen's transposed assignment goes one element at a time, six times slower at
/// 64 x 64).
template <class T>
void transpose(const T* a, Index rows, Index cols, T* out);

}  // namespace marl::nn::kernels
