#include "core/results.hpp"

#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "core/text.hpp"

namespace marl {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, std::string_view content) {
  write_file_atomically(path, {content});
}

void write_file_atomically(const fs::path& path, std::initializer_list<std::string_view> pieces) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    for (const std::string_view content : pieces) {
      out.write(content.data(), static_cast<std::streamsize>(content.size()));
    }
    out.flush();
    if (!out)
      throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + ": " + ec.message());
}

CurveWriter::CurveWriter(fs::path path, std::vector<Column> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  fs::path partial = path_;
  partial += ".partial";
  file_ = std::fopen(partial.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot create " + partial.string() + ": " + std::strerror(errno));
  }
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    header += (i ? "," : "") + columns_[i].name;
  }
  header += '\n';
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() || std::fflush(file_)) {
    const std::string why = std::strerror(errno);
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error("cannot write " + partial.string() + ": " + why);
  }
  bytes_ = header.size();
}

CurveWriter CurveWriter::resume(fs::path path, std::vector<Column> columns, std::uint64_t bytes) {
  fs::path partial = path;
  partial += ".partial";
  std::error_code ec;
  const auto size = fs::file_size(partial, ec);
  if (ec || size < bytes) {
    throw std::runtime_error(partial.string() + " is shorter than its checkpoint says (" +
                             std::to_string(bytes) + " bytes)");
  }
  fs::resize_file(partial, bytes, ec);
  if (ec) throw std::runtime_error("cannot cut " + partial.string() + ": " + ec.message());
  CurveWriter w;
  w.path_ = std::move(path);
  w.columns_ = std::move(columns);
  w.file_ = std::fopen(partial.c_str(), "ab");
  if (!w.file_) {
    throw std::runtime_error("cannot open " + partial.string() + ": " + std::strerror(errno));
  }
  w.bytes_ = bytes;
  return w;
}

CurveWriter::CurveWriter(CurveWriter&& other) noexcept {
  *this = std::move(other);
}

CurveWriter& CurveWriter::operator=(CurveWriter&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    file_ = std::exchange(other.file_, nullptr);
    bytes_ = other.bytes_;
  }
  return *this;
}

CurveWriter::~CurveWriter() {
  // An unfinished curve stays as .partial: the run did not complete.
  if (file_) std::fclose(file_);
}

void CurveWriter::append(std::span<const double> row) {
  if (!file_) throw std::logic_error("curve written before it was opened");
  if (row.size() != columns_.size()) {
    throw std::logic_error("curve row has " + std::to_string(row.size()) + " values for " +
                           std::to_string(columns_.size()) + " columns");
  }
  line_.clear();
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i) line_ += ',';
    const double v = row[i];
    if (columns_[i].kind == ColumnKind::Int && std::isfinite(v)) {
      line_ += std::to_string(static_cast<long long>(v));
    } else {
      line_ += format_real(v);
    }
  }
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size() || std::fflush(file_)) {
    throw std::runtime_error("cannot write " + path_.string() +
                             ".partial: " + std::strerror(errno));
  }
  bytes_ += line_.size();
}

void CurveWriter::finish() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) {
    throw std::runtime_error("cannot write " + path_.string() +
                             ".partial: " + std::strerror(errno));
  }
  fs::path partial = path_;
  partial += ".partial";
  std::error_code ec;
  fs::rename(partial, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + partial.string() + ": " + ec.message());
}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string file_fingerprint(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::uint64_t hash = fnv1a64({});
  std::uint64_t bytes = 0;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    hash = fnv1a64({buffer.data(), n}, hash);
    bytes += n;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return std::to_string(bytes) + ":" + hex;
}

namespace {
// The length of the well-formed UTF-8 sequence at text[i], or 0 when the byte there starts none
// (overlong forms, surrogates and code points past U+10FFFF are not well formed).
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xbf;
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;
    if (b0 == 0xed) hi = 0x9f;
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;
    if (b0 == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const unsigned b = byte(i + k);
    if (b < (k == 1 ? lo : 0x80u) || b > (k == 1 ? hi : 0xbfu)) return 0;
  }
  return n;
}
}  // namespace

std::string json_quote(std::string_view text) {
  std::string s = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      // JSON is UTF-8: a well-formed sequence is kept, a byte that is not (a path on a
      // filesystem that allows any bytes) is written as \u00XX, its value as a code point.
      const std::size_t n = utf8_sequence_length(text, i);
      if (n == 0) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
        s += buf;
      } else {
        s.append(text.substr(i, n));
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"':
        s += "\\\"";
        break;
      case '\\':
        s += "\\\\";
        break;
      case '\n':
        s += "\\n";
        break;
      case '\t':
        s += "\\t";
        break;
      case '\r':
        s += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          s += buf;
        } else {
          s += c;
        }
    }
  }
  return s + "\"";
}

namespace {
std::string json_value(const Value& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    // JSON has no NaN or infinity: those become null.
    std::string operator()(double d) const { return std::isfinite(d) ? format_real(d) : "null"; }
    std::string operator()(const std::string& s) const { return json_quote(s); }
  };
  return std::visit(Visitor{}, value);
}
}  // namespace

void JsonObject::set(const std::string& key, Value value) {
  for (auto& m : members_) {
    if (m.first == key) {
      m.second = json_value(value);
      return;
    }
  }
  members_.emplace_back(key, json_value(value));
}

void JsonObject::set_object(const std::string& key, JsonObject object) {
  const std::string text = object.dump(2);
  for (auto& m : members_) {
    if (m.first == key) {
      m.second = text;
      return;
    }
  }
  members_.emplace_back(key, text);
}

std::string JsonObject::dump(int indent) const {
  if (members_.empty()) return "{}";
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  std::string s = "{\n";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    s += pad + json_quote(members_[i].first) + ": " + members_[i].second;
    s += (i + 1 < members_.size()) ? ",\n" : "\n";
  }
  return s + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

}  // namespace marl
