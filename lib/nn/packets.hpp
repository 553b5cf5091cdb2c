#pragma once

#include <Eigen/Core>

// Eigen's packet types are vector types with alignment attributes, which a template argument
// drops (GCC warns); Eigen's own PacketBlock instantiations do the same inside system headers.
#pragma GCC diagnostic ignored "-Wignored-attributes"

/// The vector types of the build's instruction-set level, as the hand-written kernels
/// (dense_kernels.cpp, conv_kernels.cpp) use them: only those files include this header.
namespace marl::nn::kernels::packets {

namespace ei = Eigen::internal;
using Index = Eigen::Index;

template <class T>
using Packet = typename ei::packet_traits<T>::type;
template <class T>
constexpr Index kLanes = ei::unpacket_traits<Packet<T>>::size;
/// 32 with AVX-512, 16 with SSE and AVX: how many accumulators a register tile may hold.
constexpr int kVectorRegisters = EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS;

}  // namespace marl::nn::kernels::packets
