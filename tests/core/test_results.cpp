#include "core/results.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "core/checkpoint.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

TEST(FormatReal, RoundTripsExactly) {
  Rng rng(4);
  for (int i = 0; i < 10000; ++i) {
    const double x =
        (rng.uniform() - 0.5) * std::pow(10.0, static_cast<double>(rng.below(40)) - 20);
    const std::string text = format_real(x);
    double back = 0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    ASSERT_EQ(back, x) << text;
  }
  EXPECT_EQ(format_real(0.1), "0.1");
  EXPECT_EQ(format_real(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(CurveWriter, StaysPartialUntilFinished) {
  testing::TempDir dir;
  const auto path = dir.path() / "curves.csv";
  {
    CurveWriter w(path, {{"step", CurveWriter::ColumnKind::Int}, {"value"}});
    const double row[] = {3, 0.25};
    w.append(row);
    EXPECT_FALSE(std::filesystem::exists(path));
    // Rows are on disk as soon as they are appended: a killed run keeps them.
    EXPECT_EQ(testing::read_text(dir.path() / "curves.csv.partial"), "step,value\n3,0.25\n");
    const double bad[] = {1};
    EXPECT_THROW(w.append(bad), std::logic_error);
    w.finish();
  }
  EXPECT_EQ(testing::read_text(path), "step,value\n3,0.25\n");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "curves.csv.partial"));
}

TEST(WriteFileAtomically, ReplacesWholeFilesAndLeavesNoTemporary) {
  testing::TempDir dir;
  const auto path = dir.path() / "summary.json";
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  EXPECT_EQ(testing::read_text(path), "second");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "summary.json.tmp"));
}

TEST(WriteFileAtomically, WritesPiecesOneAfterAnother) {
  testing::TempDir dir;
  const auto path = dir.path() / "f.bin";
  write_file_atomically(path, {"head", "", "body", std::string_view("\0tail", 5)});
  EXPECT_EQ(testing::read_text(path), std::string("headbody\0tail", 13));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "f.bin.tmp"));
}

// A checkpoint's buffer is sized by a counting pass of the same save: the two must agree.
TEST(StateWriter, ACountingWriterCountsWhatAKeepingOneKeeps) {
  const auto save = [](StateWriter& w) {
    w.put(std::int64_t{7});
    w.put_vector(std::vector<float>(1000, 1.5f));
    w.put_text("text");
    w.put_array(std::span<const int>());
  };
  StateWriter count = StateWriter::counting(), keep;
  save(count);
  keep.reserve(count.size());
  save(keep);
  EXPECT_EQ(count.size(), keep.bytes().size());
  EXPECT_EQ(count.size(), 8u + 8 + 4000 + 8 + 4 + 8);
  EXPECT_TRUE(count.bytes().empty());
}

TEST(JsonObject, EscapesAndKeepsOrder) {
  JsonObject o;
  o.set("b", std::string("quote \" and \\ and \n"));
  o.set("a", std::int64_t{3});
  o.set("nan", std::numeric_limits<double>::quiet_NaN());
  o.set("a", 2.5);
  JsonObject inner;
  inner.set("ok", true);
  o.set_object("inner", inner);
  EXPECT_EQ(o.dump(),
            "{\n  \"b\": \"quote \\\" and \\\\ and \\n\",\n  \"a\": 2.5,\n  \"nan\": null,\n"
            "  \"inner\": {\n    \"ok\": true\n  }\n}");
}

}  // namespace
}  // namespace marl
