#pragma once

#include <filesystem>

#include "core/checkpoint.hpp"
#include "nn/network.hpp"
#include "nn/optimizer.hpp"

namespace marl::nn {

/// Model files ("MARLNET" format, version 1): the topology text, the parameters and, optionally,
/// the optimizer's state, closed by a 64-bit checksum. Written to a temporary name and renamed.
template <class T>
void save_network(const std::filesystem::path& path, const Network<T>& network,
                  Optimizer<T>* optimizer = nullptr);

/// Loads into an existing network (and optimizer, if given and the file has its state). A file
/// that is not a model file, is truncated or corrupted, was saved with another precision or
/// topology, or holds another optimizer's state is refused with an InputError naming the file,
/// and nothing is changed: the network is never half-loaded.
template <class T>
void load_network(const std::filesystem::path& path, Network<T>& network,
                  Optimizer<T>* optimizer = nullptr);

/// A network's parameters and, if given, its optimizer's state, into and back from a checkpoint
/// (the same topology and optimizer: the run is rebuilt from its resolved config).
template <class T>
void save_state(StateWriter& w, const Network<T>& network, Optimizer<T>* optimizer = nullptr);
template <class T>
void load_state(StateReader& r, Network<T>& network, Optimizer<T>* optimizer = nullptr);
/// save_state or load_state, as the archive goes.
template <class T>
void state(StateArchive& a, Network<T>& network, Optimizer<T>* optimizer = nullptr) {
  if (a.saving()) {
    save_state(*a.writer(), network, optimizer);
  } else {
    load_state(*a.reader(), network, optimizer);
  }
}

}  // namespace marl::nn
