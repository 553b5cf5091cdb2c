#include "nn/serialization.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.hpp"
#include "core/results.hpp"

namespace marl::nn {

namespace {

constexpr char kMagic[8] = {'M', 'A', 'R', 'L', 'N', 'E', 'T', '\0'};
constexpr std::uint32_t kVersion = 1;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  return fnv1a64({data, n});
}

class Writer {
 public:
  template <class V>
  void pod(const V& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  template <class T>
  void vector(const Vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()),
                  sizeof(T) * static_cast<std::size_t>(v.size()));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end, std::string file)
      : bytes_(bytes), end_(end), file_(std::move(file)) {}
  template <class V>
  V pod() {
    need(sizeof(V));
    V v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string text() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  Vector<T> vector() {
    const auto n = pod<std::uint64_t>();
    if (n > (end_ - pos_) / sizeof(T)) fail("truncated (a vector runs past the end)");
    Vector<T> v(static_cast<Eigen::Index>(n));
    // An empty vector has no storage (data() is null, and memcpy may not be given null).
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  bool at_end() const { return pos_ == end_; }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError({file_, 0, 0}, "", "cannot load network: " + message);
  }

 private:
  void need(std::size_t n) const {
    if (n > end_ - pos_) fail("truncated");
  }
  const std::string& bytes_;
  std::size_t pos_ = sizeof kMagic + sizeof kVersion;
  std::size_t end_;
  std::string file_;
};

}  // namespace

template <class T>
void save_network(const std::filesystem::path& path, const Network<T>& network,
                  Optimizer<T>* optimizer) {
  Writer w;
  // Sized once: grown by doubling, the buffer of a large network would be held twice while the
  // last append copies it (the memory estimate counts it once).
  std::size_t size = 256 + network.topology_text().size() +
                     sizeof(T) * static_cast<std::size_t>(network.params().size());
  if (optimizer) {
    for (const auto* v : optimizer->state())
      size += 8 + sizeof(T) * static_cast<std::size_t>(v->size());
  }
  w.bytes().reserve(size);
  w.bytes().append(kMagic, sizeof kMagic);
  w.pod(kVersion);
  w.pod(static_cast<std::uint32_t>(sizeof(T)));
  w.text(network.topology_text());
  w.vector(network.params());
  if (optimizer) {
    w.text(optimizer->name());
    w.pod(static_cast<std::int64_t>(optimizer->steps()));
    const auto state = optimizer->state();
    w.pod(static_cast<std::uint32_t>(state.size()));
    for (const auto* v : state) w.vector(*v);
  } else {
    w.text("none");
  }
  const std::uint64_t checksum = fnv1a(w.bytes().data(), w.bytes().size());
  w.pod(checksum);
  write_file_atomically(path, w.bytes());
}

template <class T>
void load_network(const std::filesystem::path& path, Network<T>& network, Optimizer<T>* optimizer) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw InputError({file, 0, 0}, "", "cannot load network: not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({file, 0, 0}, "",
                     "cannot load network: " + std::generic_category().message(errno));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  const std::size_t header = sizeof kMagic + sizeof kVersion;
  if (bytes.size() < header + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw InputError({file, 0, 0}, "", "cannot load network: not a marl-run network file");
  }
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + sizeof kMagic, sizeof version);
  if (version != kVersion) {
    throw InputError({file, 0, 0}, "",
                     "cannot load network: format version " + std::to_string(version) +
                         ", this build reads version " + std::to_string(kVersion));
  }
  const std::size_t end = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + end, sizeof stored);
  Reader r(bytes, end, file);
  if (fnv1a(bytes.data(), end) != stored) r.fail("the file is truncated or corrupted (checksum)");

  if (r.pod<std::uint32_t>() != sizeof(T)) {
    r.fail("saved with another floating-point precision");
  }
  const std::string topology = r.text();
  if (topology != network.topology_text()) {
    r.fail("saved for another topology; the file has\n" + topology + "this network is\n" +
           network.topology_text());
  }
  Vector<T> params = r.vector<T>();
  if (params.size() != network.params().size()) r.fail("wrong number of parameters");
  if (!params.allFinite()) r.fail("a parameter is not finite (NaN or infinity)");
  const std::string optimizer_name = r.text();
  std::int64_t steps = 0;
  std::vector<Vector<T>> state;
  if (optimizer_name != "none") {
    steps = r.pod<std::int64_t>();
    const auto count = r.pod<std::uint32_t>();
    if (count > 16) r.fail("implausible optimizer state");
    for (std::uint32_t i = 0; i < count; ++i) state.push_back(r.vector<T>());
  }
  if (!r.at_end()) r.fail("unexpected data after the end");
  if (optimizer) {
    if (optimizer_name == "none") r.fail("the file holds no optimizer state");
    if (optimizer_name != optimizer->name()) {
      r.fail("the file holds " + optimizer_name + " state, the optimizer is " + optimizer->name());
    }
    const auto target = optimizer->state();
    if (target.size() != state.size()) r.fail("optimizer state does not match");
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state[i].size() != target[i]->size()) r.fail("optimizer state does not match");
    }
  }
  // Everything checked: commit.
  network.params() = params;
  if (optimizer) {
    const auto target = optimizer->state();
    for (std::size_t i = 0; i < state.size(); ++i) *target[i] = state[i];
    optimizer->set_steps(steps);
  }
}

template <class T>
void save_state(StateWriter& w, const Network<T>& network, Optimizer<T>* optimizer) {
  w.put_array(std::span<const T>(network.params().data(), network.params().size()));
  if (!optimizer) return;
  w.put(static_cast<std::int64_t>(optimizer->steps()));
  for (const auto* v : optimizer->state()) w.put_array(std::span<const T>(v->data(), v->size()));
}

template <class T>
void load_state(StateReader& r, Network<T>& network, Optimizer<T>* optimizer) {
  r.get_array(std::span<T>(network.params().data(), network.params().size()));
  if (!optimizer) return;
  optimizer->set_steps(r.get<std::int64_t>());
  for (auto* v : optimizer->state()) r.get_array(std::span<T>(v->data(), v->size()));
}

template void save_state<float>(StateWriter&, const Network<float>&, Optimizer<float>*);
template void load_state<float>(StateReader&, Network<float>&, Optimizer<float>*);

template void save_network<float>(const std::filesystem::path&, const Network<float>&,
                                  Optimizer<float>*);
template void save_network<double>(const std::filesystem::path&, const Network<double>&,
                                   Optimizer<double>*);
template void load_network<float>(const std::filesystem::path&, Network<float>&, Optimizer<float>*);
template void load_network<double>(const std::filesystem::path&, Network<double>&,
                                   Optimizer<double>*);

}  // namespace marl::nn
