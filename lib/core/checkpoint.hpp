#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace marl {

/// The bytes of a learner's state in a checkpoint: plain values and arrays, read back by
/// StateReader in the same order. Only trivially copyable values go in; each part of a learner
/// writes its own (a replay memory, a network, a random stream).
class StateWriter {
 public:
  /// A writer that keeps what it is given.
  StateWriter() = default;
  /// A writer that only counts the bytes it is given, to reserve a keeping one's buffer.
  static StateWriter counting() {
    StateWriter w;
    w.counting_ = true;
    return w;
  }

  /// One plain value.
  template <class V>
  requires std::is_trivially_copyable_v<V>
  void put(const V& v) { append(reinterpret_cast<const char*>(&v), sizeof v); }
  /// An array, with its length.
  template <class V>
  requires std::is_trivially_copyable_v<V>
  void put_array(std::span<const V> values) {
    put(static_cast<std::uint64_t>(values.size()));
    if (!values.empty())
      append(reinterpret_cast<const char*>(values.data()), sizeof(V) * values.size());
  }
  /// A vector, with its length.
  template <class V>
  void put_vector(const std::vector<V>& values) {
    put_array(std::span<const V>(values));
  }
  /// A string, with its length.
  void put_text(std::string_view text) { put_array(std::span<const char>(text)); }

  /// Everything written so far (empty for a counting writer).
  const std::string& bytes() const { return bytes_; }
  /// The bytes written so far (kept or counted).
  std::size_t size() const { return counting_ ? counted_ : bytes_.size(); }
  /// Makes room for `n` bytes in one allocation.
  void reserve(std::size_t n) {
    if (!counting_) bytes_.reserve(n);
  }

 private:
  void append(const char* data, std::size_t n) {
    if (counting_) {
      counted_ += n;
    } else {
      bytes_.append(data, n);
    }
  }

  std::string bytes_;
  bool counting_ = false;
  std::size_t counted_ = 0;
};

/// Reads what a StateWriter wrote; any mismatch (a short file, an array of another length than
/// the one being restored) is an InputError naming the checkpoint, never a crash.
class StateReader {
 public:
  /// Over `bytes` (which must outlive the reader); `where` names the checkpoint in messages.
  StateReader(std::string_view bytes, std::string where)
      : bytes_(bytes), where_(std::move(where)) {}

  /// The next plain value.
  template <class V>
  requires std::is_trivially_copyable_v<V> V get() {
    need(sizeof(V));
    // Through raw storage: V need not be default-constructible (a random generator is not).
    alignas(V) unsigned char raw[sizeof(V)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(V));
    pos_ += sizeof(V);
    return std::bit_cast<V>(raw);
  }
  /// The next value, which must lie in [lo, hi]: a counter of the run (a step, an episode), so
  /// that a checkpoint of another length of run is refused instead of looping far past its end.
  template <class V>
  requires std::is_arithmetic_v<V> V get_in(V lo, V hi, std::string_view what) {
    const V v = get<V>();
    if (!(v >= lo && v <= hi)) {
      fail("holds " + std::string(what) + " " + std::to_string(v) + ", outside this run's [" +
           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  /// The next array into `out`, which must have its length already (a replay memory of the
  /// config's capacity).
  template <class V>
  requires std::is_trivially_copyable_v<V>
  void get_array(std::span<V> out) {
    const auto n = get<std::uint64_t>();
    if (n != out.size()) {
      fail("holds an array of " + std::to_string(n) + " values where this run has " +
           std::to_string(out.size()));
    }
    need(n * sizeof(V));
    // An empty array may have no storage, and memcpy may not be given null.
    if (n > 0) std::memcpy(out.data(), bytes_.data() + pos_, n * sizeof(V));
    pos_ += n * sizeof(V);
  }
  /// The next array as a vector of whatever length it has.
  template <class V>
  void get_vector(std::vector<V>& out) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(V)) fail("is truncated (an array runs past its end)");
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), bytes_.data() + pos_, n * sizeof(V));
    pos_ += n * sizeof(V);
  }
  /// The next string.
  std::string get_text() {
    std::vector<char> chars;
    get_vector(chars);
    return {chars.begin(), chars.end()};
  }
  /// Whether everything was read.
  bool at_end() const { return pos_ == bytes_.size(); }
  /// An InputError about the checkpoint.
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError({where_, 0, 0}, "", "checkpoint " + message);
  }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - pos_) fail("is truncated");
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::string where_;
};

/// Both directions of a checkpoint in one: a learner lists its state once, in a function
/// `state(StateArchive&)`, and the archive writes each item (saving) or reads it back in the same
/// order (restoring), so the two can never disagree (Acme's save and restore in one). While
/// saving, nothing is changed: the function is called twice for one checkpoint (to count the
/// bytes, then to write them).
class StateArchive {
 public:
  /// An archive that writes to `w`.
  explicit StateArchive(StateWriter& w) : writer_(&w) {}
  /// An archive that reads from `r`.
  explicit StateArchive(StateReader& r) : reader_(&r) {}

  /// Whether this archive writes (a checkpoint being saved) rather than reads.
  bool saving() const { return writer_ != nullptr; }

  /// One plain value.
  template <class V>
  requires std::is_trivially_copyable_v<V>
  void value(V& v) {
    if (writer_) {
      writer_->put(v);
    } else {
      v = reader_->get<V>();
    }
  }
  /// Several plain values, in order.
  template <class... V>
  void values(V&... v) {
    (value(v), ...);
  }
  /// A counter of the run, which must read back within [lo, hi] (StateReader::get_in).
  template <class V>
  requires std::is_arithmetic_v<V>
  void counter(V& v, V lo, V hi, std::string_view what) {
    if (writer_) {
      writer_->put(v);
    } else {
      v = reader_->get_in<V>(lo, hi, what);
    }
  }
  /// An array of the length this run gives it (a parameter vector): read back only into that
  /// length.
  template <class V>
  requires std::is_trivially_copyable_v<V>
  void array(std::span<V> v) {
    if (writer_) {
      writer_->put_array(std::span<const V>(v));
    } else {
      reader_->get_array(v);
    }
  }
  /// A vector of whatever length it has.
  template <class V>
  void vector(std::vector<V>& v) {
    if (writer_) {
      writer_->put_vector(v);
    } else {
      reader_->get_vector(v);
    }
  }
  /// A part with its own save(StateWriter&) const and load(StateReader&, extra...) (or
  /// restore(StateReader&, extra...)).
  template <class Part, class... Extra>
  void part(Part& p, Extra&&... extra) {
    if (writer_) {
      p.save(*writer_);
    } else if constexpr (requires { p.load(*reader_, std::forward<Extra>(extra)...); }) {
      p.load(*reader_, std::forward<Extra>(extra)...);
    } else {
      p.restore(*reader_, std::forward<Extra>(extra)...);
    }
  }
  /// The writer (nullptr while restoring), for a part whose two directions take different
  /// arguments.
  StateWriter* writer() const { return writer_; }
  /// The reader (nullptr while saving), likewise.
  StateReader* reader() const { return reader_; }
  /// While restoring: an InputError about the checkpoint when `ok` is false.
  void require(bool ok, const std::string& message) const {
    if (reader_ && !ok) reader_->fail(message);
  }
  /// While restoring: refuses a checkpoint with bytes left over, naming whose state it was.
  void finish(std::string_view whose) const {
    if (reader_ && !reader_->at_end()) {
      reader_->fail("holds more than " + std::string(whose) + "'s state");
    }
  }

 private:
  StateWriter* writer_ = nullptr;
  StateReader* reader_ = nullptr;
};

}  // namespace marl
