#pragma once

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/schema.hpp"

namespace marl {

// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees half a file.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// A learning curve written row by row. Rows go to "<name>.partial", each row in one write and
// flushed, so a killed run keeps every finished row; finish() renames the file to its real name.
class CurveWriter {
 public:
  enum class ColumnKind { Int, Real };
  struct Column {
    std::string name;
    ColumnKind kind = ColumnKind::Real;
  };

  CurveWriter() = default;
  CurveWriter(std::filesystem::path path, std::vector<Column> columns);
  CurveWriter(CurveWriter&&) noexcept;
  CurveWriter& operator=(CurveWriter&&) noexcept;
  ~CurveWriter();

  bool is_open() const { return file_ != nullptr; }
  const std::vector<Column>& columns() const { return columns_; }
  // One value per column; Int columns are written as integers, NaN as "nan".
  void append(std::span<const double> row);
  void finish();

 private:
  std::filesystem::path path_;
  std::vector<Column> columns_;
  std::FILE* file_ = nullptr;
  std::string line_;
};

// A JSON object with keys in insertion order (summary.json).
class JsonObject {
 public:
  void set(const std::string& key, Value value);
  void set_object(const std::string& key, JsonObject object);
  std::string dump(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  // key -> serialized value
};

std::string json_quote(std::string_view text);

}  // namespace marl
