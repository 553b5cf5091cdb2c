#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/schema.hpp"

namespace marl {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees half a file.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
/// The same with the content in pieces, written one after another (never joined in memory).
void write_file_atomically(const std::filesystem::path& path,
                           std::initializer_list<std::string_view> pieces);

/// A learning curve written row by row. Rows go to "<name>.partial", each row in one write and
/// flushed, so a killed run keeps every finished row; finish() renames the file to its real name.
class CurveWriter {
 public:
  /// Int columns are written as integers, Real ones with round-trip precision.
  enum class ColumnKind { Int, Real };
  /// One column of the curve: its header name and how its values are written.
  struct Column {
    std::string name;                    ///< header name
    ColumnKind kind = ColumnKind::Real;  ///< how values are written
  };

  CurveWriter() = default;
  /// Opens `path` with a `.partial` suffix and writes the header line.
  CurveWriter(std::filesystem::path path, std::vector<Column> columns);
  /// Continues the `.partial` file of `path` after its first `bytes` (a resumed run: what a
  /// killed run wrote after its checkpoint is cut, and written again the same).
  static CurveWriter resume(std::filesystem::path path, std::vector<Column> columns,
                            std::uint64_t bytes);
  /// Moves the open file along.
  CurveWriter(CurveWriter&&) noexcept;
  /// Finishes the current file (if any) and takes over the other one.
  CurveWriter& operator=(CurveWriter&&) noexcept;
  ~CurveWriter();

  /// Whether rows can still be written.
  bool is_open() const { return file_ != nullptr; }
  /// Bytes in the file so far.
  std::uint64_t bytes_written() const { return bytes_; }
  /// The columns in order.
  const std::vector<Column>& columns() const { return columns_; }
  /// One value per column; Int columns are written as integers, NaN as "nan".
  void append(std::span<const double> row);
  /// Closes the file and renames it to its final name (the run completed).
  void finish();

 private:
  std::filesystem::path path_;
  std::vector<Column> columns_;
  std::FILE* file_ = nullptr;
  std::string line_;
  std::uint64_t bytes_ = 0;
};

/// A JSON object with keys in insertion order (summary.json).
class JsonObject {
 public:
  /// Sets (or replaces) a scalar entry.
  void set(const std::string& key, Value value);
  /// Sets (or replaces) a nested object.
  void set_object(const std::string& key, JsonObject object);
  /// The object as JSON text, keys in insertion order.
  std::string dump(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  ///< key -> serialized value
};

/// The 64-bit FNV-1a hash of `bytes`, continuing from `hash` (the offset basis by default).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = 14695981039346656037ull);

/// A file's size and 64-bit FNV-1a checksum, "<bytes>:<16 hex digits>": the run lists one per
/// file in summary.json, and eval refuses a file whose fingerprint changed. Throws
/// std::runtime_error for a file that cannot be read.
std::string file_fingerprint(const std::filesystem::path& path);

/// `text` as a JSON string literal, quotes and escapes included.
std::string json_quote(std::string_view text);

}  // namespace marl
