#include "nn/dense_kernels.hpp"

#include "nn/packets.hpp"

namespace marl::nn::kernels {

namespace {

using namespace packets;

// Above this many weights a layer goes to Eigen, whose blocking keeps a large W in cache where
// these kernels stream it once per four columns of the result. With 32 vector registers
// (AVX-512) the 4 x 4 tile is ahead of Eigen up to 256 x 256; with 16 (SSE, AVX2) the 2 x 4 tile
// is level with it at 64 x 64 and 10-25% behind at 128 and 256 (bench: docs/benchmarks.md).
constexpr Index kMaxSmallWeights = kVectorRegisters >= 32 ? 65536 : 8192;

// Packets of rows per register tile: 4 x 4 accumulators fit 32 vector registers (AVX-512),
// 2 x 4 fit 16 (SSE, AVX).
constexpr int kRowPackets = kVectorRegisters >= 32 ? 4 : 2;
constexpr int kCols = 4;

template <class T>
using ConstMap = Eigen::Map<const Matrix<T>, 0, Eigen::OuterStride<>>;
template <class T>
using MutMap = Eigen::Map<Matrix<T>, 0, Eigen::OuterStride<>>;

enum class Epilogue { Store, Accumulate, Relu, LeakyRelu };

Epilogue epilogue_of(Activation f) {
  if (f == Activation::Relu) return Epilogue::Relu;
  if (f == Activation::LeakyRelu) return Epilogue::LeakyRelu;
  return Epilogue::Store;  // linear; tanh and sigmoid are applied after the product
}

template <Epilogue E, class T>
T finish_scalar(T v, T slope) {
  // NaN < 0 is false, so a NaN passes through the activation and the divergence checks see it.
  if constexpr (E == Epilogue::Relu) return v < T(0) ? T(0) : v;
  if constexpr (E == Epilogue::LeakyRelu) return v < T(0) ? v * slope : v;
  return v;
}

template <Epilogue E, class P>
P finish(const P& v, const P& slope) {
  if constexpr (E == Epilogue::Relu) return ei::pmax<Eigen::PropagateNaN>(v, ei::pset1<P>(0));
  // max(v, slope v) is v above 0 and slope v below, for 0 < slope < 1.
  if constexpr (E == Epilogue::LeakyRelu)
    return ei::pmax<Eigen::PropagateNaN>(v, ei::pmul(v, slope));
  return v;
}

// C(i : i + MP lanes, j : j + NR) (op)= A(i.., :) B(:, j..) + bias, with A column-major and
// B(p, q) = b[p * sk + q * sn]: the outer-product form, one broadcast of B per column and step.
template <int MP, int NR, Epilogue E, class T>
EIGEN_ALWAYS_INLINE void outer_tile(Index i, Index j, Index K, const T* a, Index lda, const T* b,
                                    Index sk, Index sn, T* c, Index ldc, const T* bias, T slope) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  P acc[MP][NR];
  for (int p = 0; p < MP; ++p) {
    const P init = bias ? ei::ploadu<P>(bias + i + p * L) : ei::pset1<P>(T(0));
    for (int q = 0; q < NR; ++q) {
      acc[p][q] = E == Epilogue::Accumulate ? ei::ploadu<P>(c + i + p * L + (j + q) * ldc) : init;
    }
  }
  const T* ak = a + i;
  const T* bk = b + j * sn;
  for (Index s = 0; s < K; ++s, ak += lda, bk += sk) {
    P av[MP];
    for (int p = 0; p < MP; ++p) av[p] = ei::ploadu<P>(ak + p * L);
    for (int q = 0; q < NR; ++q) {
      const P bv = ei::pset1<P>(bk[q * sn]);
      for (int p = 0; p < MP; ++p) acc[p][q] = ei::pmadd(av[p], bv, acc[p][q]);
    }
  }
  const P slopes = ei::pset1<P>(slope);
  for (int p = 0; p < MP; ++p) {
    for (int q = 0; q < NR; ++q) {
      ei::pstoreu(c + i + p * L + (j + q) * ldc, finish<E>(acc[p][q], slopes));
    }
  }
}

template <int MP, Epilogue E, class T>
void outer_rows(Index i, Index N, Index K, const T* a, Index lda, const T* b, Index sk, Index sn,
                T* c, Index ldc, const T* bias, T slope) {
  Index j = 0;
  for (; j + kCols <= N; j += kCols) {
    outer_tile<MP, kCols, E>(i, j, K, a, lda, b, sk, sn, c, ldc, bias, slope);
  }
  for (; j < N; ++j) outer_tile<MP, 1, E>(i, j, K, a, lda, b, sk, sn, c, ldc, bias, slope);
}

// C (M x N) (op)= A (M x K) B + bias for M of at least one packet; rows past the last whole
// packet are done one scalar at a time.
template <Epilogue E, class T>
void outer_product(Index M, Index N, Index K, const T* a, Index lda, const T* b, Index sk, Index sn,
                   T* c, Index ldc, const T* bias, T slope) {
  constexpr Index L = kLanes<T>;
  Index i = 0;
  for (; i + kRowPackets * L <= M; i += kRowPackets * L) {
    outer_rows<kRowPackets, E>(i, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
  }
  for (; i + L <= M; i += L) outer_rows<1, E>(i, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
  for (; i < M; ++i) {
    for (Index j = 0; j < N; ++j) {
      T s = E == Epilogue::Accumulate ? c[i + j * ldc] : (bias ? bias[i] : T(0));
      for (Index p = 0; p < K; ++p) s += a[i + p * lda] * b[p * sk + j * sn];
      c[i + j * ldc] = finish_scalar<E>(s, slope);
    }
  }
}

template <class T>
void outer_product_as(Epilogue e, Index M, Index N, Index K, const T* a, Index lda, const T* b,
                      Index sk, Index sn, T* c, Index ldc, const T* bias, T slope) {
  switch (e) {
    case Epilogue::Relu:
      return outer_product<Epilogue::Relu>(M, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
    case Epilogue::LeakyRelu:
      return outer_product<Epilogue::LeakyRelu>(M, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
    case Epilogue::Accumulate:
      return outer_product<Epilogue::Accumulate>(M, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
    case Epilogue::Store:
      return outer_product<Epilogue::Store>(M, N, K, a, lda, b, sk, sn, c, ldc, bias, slope);
  }
}

// C(i, j..) = f(sum_d A(d, i) B(d, j) + bias_i) with the columns of A and B contiguous: the
// dot-product form, for results of fewer rows than a packet (an output layer of a few actions).
template <int NR, Epilogue E, class T>
EIGEN_ALWAYS_INLINE void dot_tile(Index i, Index j, Index D, const T* a, Index lda, const T* b,
                                  Index ldb, T* c, Index ldc, const T* bias, T slope) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  P acc[NR];
  for (int q = 0; q < NR; ++q) acc[q] = ei::pset1<P>(T(0));
  const T* ai = a + i * lda;
  Index d = 0;
  for (; d + L <= D; d += L) {
    const P av = ei::ploadu<P>(ai + d);
    for (int q = 0; q < NR; ++q)
      acc[q] = ei::pmadd(av, ei::ploadu<P>(b + (j + q) * ldb + d), acc[q]);
  }
  for (int q = 0; q < NR; ++q) {
    T s = ei::predux(acc[q]);
    const T* bj = b + (j + q) * ldb;
    for (Index e = d; e < D; ++e) s += ai[e] * bj[e];
    c[i + (j + q) * ldc] = finish_scalar<E>(bias ? s + bias[i] : s, slope);
  }
}

template <Epilogue E, class T>
void dot_product(Index M, Index N, Index D, const T* a, Index lda, const T* b, Index ldb, T* c,
                 Index ldc, const T* bias, T slope) {
  for (Index i = 0; i < M; ++i) {
    Index j = 0;
    for (; j + kCols <= N; j += kCols)
      dot_tile<kCols, E>(i, j, D, a, lda, b, ldb, c, ldc, bias, slope);
    for (; j < N; ++j) dot_tile<1, E>(i, j, D, a, lda, b, ldb, c, ldc, bias, slope);
  }
}

// dw(r.., c..) += sum_s dy(r, s) x(c.., s) with the packets along the columns of dw (the rows
// of x), for dw of fewer rows than a packet; dw's rows are strided, so they are gathered and
// scattered once per tile.
template <int R, int CP, class T>
EIGEN_ALWAYS_INLINE void row_tile(Index r, Index c, const T* dy, Index lddy, const T* x, Index ldx,
                                  Index n, T* dw, Index m) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  P acc[R][CP];
  for (int u = 0; u < R; ++u) {
    for (int p = 0; p < CP; ++p) acc[u][p] = ei::pgather<T, P>(dw + r + u + (c + p * L) * m, m);
  }
  for (Index s = 0; s < n; ++s) {
    P xv[CP];
    for (int p = 0; p < CP; ++p) xv[p] = ei::ploadu<P>(x + c + p * L + s * ldx);
    for (int u = 0; u < R; ++u) {
      const P g = ei::pset1<P>(dy[r + u + s * lddy]);
      for (int p = 0; p < CP; ++p) acc[u][p] = ei::pmadd(xv[p], g, acc[u][p]);
    }
  }
  for (int u = 0; u < R; ++u) {
    for (int p = 0; p < CP; ++p) ei::pscatter<T, P>(dw + r + u + (c + p * L) * m, acc[u][p], m);
  }
}

template <int R, class T>
void row_block(Index r, const T* dy, Index lddy, Index m, const T* x, Index ldx, Index k, Index n,
               T* dw) {
  constexpr Index L = kLanes<T>;
  Index c = 0;
  for (; c + 4 * L <= k; c += 4 * L) row_tile<R, 4>(r, c, dy, lddy, x, ldx, n, dw, m);
  for (; c + L <= k; c += L) row_tile<R, 1>(r, c, dy, lddy, x, ldx, n, dw, m);
  for (; c < k; ++c) {
    for (int u = 0; u < R; ++u) {
      T s = dw[r + u + c * m];
      for (Index t = 0; t < n; ++t) s += dy[r + u + t * lddy] * x[c + t * ldx];
      dw[r + u + c * m] = s;
    }
  }
}

template <class T>
void transpose_into(const T* a, Index rows, Index cols, Scratch<T>& scratch) {
  scratch.resize(static_cast<std::size_t>(rows * cols));
  transpose(a, rows, cols, scratch.data());
}

}  // namespace

template <class T>
void dense_forward(const T* w, Index m, Index k, const T* x, Index ldx, Index n, T* y, Index ldy,
                   Activation f, T leaky_slope, Scratch<T>& scratch) {
  const T* bias = w + m * k;
  const Epilogue e = epilogue_of(f);
  if (m * k > kMaxSmallWeights) {
    MutMap<T> out(y, m, n, Eigen::OuterStride<>(ldy));
    out.noalias() = ConstMap<T>(w, m, k, Eigen::OuterStride<>(m)) *
                    ConstMap<T>(x, k, n, Eigen::OuterStride<>(ldx));
    out.colwise() += Eigen::Map<const Vector<T>>(bias, m);
    apply_activation<T>(f, leaky_slope, out);
    return;
  }
  if (m >= kLanes<T>) {
    outer_product_as(e, m, n, k, w, m, x, 1, ldx, y, ldy, bias, leaky_slope);
  } else {
    transpose_into(w, m, k, scratch);  // the rows of W, each contiguous
    switch (e) {
      case Epilogue::Relu:
        dot_product<Epilogue::Relu>(m, n, k, scratch.data(), k, x, ldx, y, ldy, bias, leaky_slope);
        break;
      case Epilogue::LeakyRelu:
        dot_product<Epilogue::LeakyRelu>(m, n, k, scratch.data(), k, x, ldx, y, ldy, bias,
                                         leaky_slope);
        break;
      default:
        dot_product<Epilogue::Store>(m, n, k, scratch.data(), k, x, ldx, y, ldy, bias, leaky_slope);
    }
  }
  if (e == Epilogue::Store && f != Activation::Linear) {
    apply_activation<T>(f, leaky_slope, MutMap<T>(y, m, n, Eigen::OuterStride<>(ldy)));
  }
}

template <class T>
void add_outer_products(const T* dy, Index lddy, Index m, const T* x, Index ldx, Index k, Index n,
                        T* dw) {
  if (m * k > kMaxSmallWeights) {
    MutMap<T>(dw, m, k, Eigen::OuterStride<>(m)).noalias() +=
        ConstMap<T>(dy, m, n, Eigen::OuterStride<>(lddy)) *
        ConstMap<T>(x, k, n, Eigen::OuterStride<>(ldx)).transpose();
    return;
  }
  if (m >= kLanes<T>) {
    // B(s, c) = x(c, s): step ldx along the batch, 1 along the columns of dw.
    outer_product<Epilogue::Accumulate, T>(m, k, n, dy, lddy, x, ldx, 1, dw, m, nullptr, T(0));
    return;
  }
  Index r = 0;
  for (; r + 2 <= m; r += 2) row_block<2>(r, dy, lddy, m, x, ldx, k, n, dw);
  for (; r < m; ++r) row_block<1>(r, dy, lddy, m, x, ldx, k, n, dw);
}

template <class T>
void transposed_product(const T* w, Index m, Index k, const T* dy, Index lddy, Index n, T* dx,
                        Index lddx, Scratch<T>& scratch) {
  // W^T is transposed once (a few hundred nanoseconds at 64 x 64) so the product is the
  // outer-product form; a result of fewer rows than a packet or a large W goes to Eigen.
  if (m * k > kMaxSmallWeights || k < kLanes<T>) {
    MutMap<T>(dx, k, n, Eigen::OuterStride<>(lddx)).noalias() =
        ConstMap<T>(w, m, k, Eigen::OuterStride<>(m)).transpose() *
        ConstMap<T>(dy, m, n, Eigen::OuterStride<>(lddy));
    return;
  }
  transpose_into(w, m, k, scratch);
  outer_product<Epilogue::Store, T>(k, n, m, scratch.data(), k, dy, 1, lddy, dx, lddx, nullptr,
                                    T(0));
}

template <class T>
void transpose(const T* a, Index rows, Index cols, T* out) {
  using P = Packet<T>;
  constexpr Index L = kLanes<T>;
  Index i = 0;
  for (; i + L <= rows; i += L) {
    Index j = 0;
    for (; j + L <= cols; j += L) {
      ei::PacketBlock<P, L> block;
      for (Index q = 0; q < L; ++q) block.packet[q] = ei::ploadu<P>(a + i + (j + q) * rows);
      ei::ptranspose(block);
      for (Index q = 0; q < L; ++q) ei::pstoreu(out + j + (i + q) * cols, block.packet[q]);
    }
    for (; j < cols; ++j) {
      for (Index r = i; r < i + L; ++r) out[j + r * cols] = a[r + j * rows];
    }
  }
  for (; i < rows; ++i) {
    for (Index j = 0; j < cols; ++j) out[j + i * cols] = a[i + j * rows];
  }
}

#define MARL_DENSE_KERNELS(T)                                                                     \
  template void dense_forward<T>(const T*, Index, Index, const T*, Index, Index, T*, Index,       \
                                 Activation, T, Scratch<T>&);                                     \
  template void add_outer_products<T>(const T*, Index, Index, const T*, Index, Index, Index, T*); \
  template void transposed_product<T>(const T*, Index, Index, const T*, Index, Index, T*, Index,  \
                                      Scratch<T>&);                                               \
  template void transpose<T>(const T*, Index, Index, T*);
MARL_DENSE_KERNELS(float)
MARL_DENSE_KERNELS(double)
#undef MARL_DENSE_KERNELS

}  // namespace marl::nn::kernels
