// data/json_spans.hpp: a large JSON file's records found as byte spans without its tree; each
// span's text parses to the same value as the whole file's element, and bad structure is the
// whole parse's one-line error.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "error_of.hpp"
#include "nova/core/error.hpp"
#include "nova/data/json_spans.hpp"
#include "nova/data/strict_json.hpp"
#include "scratch_dir.hpp"

using nova::JsonSpan;
using nova::testing::error_of;
using nova::testing::ScratchDir;
using json = nlohmann::json;

TEST(JsonSpans, ArrayElementsEqualTheWholeParseAndReadBack) {
  ScratchDir d("json_spans_array");
  const std::string text =
      " [ {\"token\": \"a\", \"x\": [1, 2, {\"y\": null}], \"s\": \"br]ack}et \\\" quote\"},\n{\"token\": \"b\", \"x\": []}, 7,"
      " -1.5e3, \"s\", true, null, [1, [2]], {} ] \n";
  const std::string path = d.write("t.json", text);
  const json whole = nova::parse_json_strict(text, path);
  std::vector<JsonSpan> spans;
  nova::scan_json_array(path, [&](std::size_t i, const JsonSpan& span, std::string_view t) {
    ASSERT_EQ(i, spans.size());
    EXPECT_EQ(nova::parse_json_strict(t, path), whole[i]) << i;
    EXPECT_EQ(std::string(t), text.substr(span.offset, span.length));
    spans.push_back(span);
  });
  ASSERT_EQ(spans.size(), whole.size());
  EXPECT_EQ(json::parse(nova::read_span(path, spans[1])), whole[1]);
  int n = 0;
  nova::scan_json_array(d.write("e.json", "[]"), [&](std::size_t, const JsonSpan&, std::string_view) { ++n; });
  EXPECT_EQ(n, 0);
}

// Records longer than the 1 MiB read chunk are scanned across chunk borders.
TEST(JsonSpans, RecordsAcrossReadChunks) {
  ScratchDir d("json_spans_chunks");
  std::mt19937 rng(3);
  json whole = json::array();
  for (int i = 0; i < 40; ++i) {
    json r = {{"token", std::to_string(i)}, {"pad", std::string(rng() % 90000, 'x')}, {"v", {i, 0.5 * i}}};
    whole.push_back(r);
  }
  const std::string path = d.write("big.json", whole.dump());
  std::size_t n = 0;
  nova::scan_json_array(path, [&](std::size_t i, const JsonSpan&, std::string_view t) {
    EXPECT_EQ(json::parse(t), whole[i]);
    ++n;
  });
  EXPECT_EQ(n, whole.size());
}

TEST(JsonSpans, ObjectMembersAndTheInnerObjectsMembers) {
  ScratchDir d("json_spans_object");
  const std::string text = R"({"meta": {"use_lidar": true}, "results": {"t1": [{"a": 1}], "t\u0032": []}, "z": 3})";
  const std::string path = d.write("r.json", text);
  std::vector<std::string> top, inner;
  nova::scan_json_object(
      path, "results",
      [&](const std::string& k, std::string_view t) { top.push_back(k + "=" + (t.empty() ? "(streamed)" : json::parse(t).dump())); },
      [&](const std::string& k, const JsonSpan& s, std::string_view t) {
        inner.push_back(k + "=" + json::parse(nova::read_span(path, s)).dump());
        EXPECT_EQ(std::string(t), nova::read_span(path, s));
      });
  EXPECT_EQ(top, (std::vector<std::string>{"meta={\"use_lidar\":true}", "results=(streamed)", "z=3"}));
  EXPECT_EQ(inner, (std::vector<std::string>{"t1=[{\"a\":1}]", "t2=[]"}));
  // A `descend` member that is not an object is an ordinary member.
  top.clear();
  nova::scan_json_object(
      d.write("n.json", R"({"results": [1]})"), "results",
      [&](const std::string& k, std::string_view t) { top.push_back(k + "=" + std::string(t)); },
      [&](const std::string&, const JsonSpan&, std::string_view) { ADD_FAILURE(); });
  EXPECT_EQ(top, (std::vector<std::string>{"results=[1]"}));
}

TEST(JsonSpans, BadStructureIsOneLineNamingTheFileAndByte) {
  ScratchDir d("json_spans_bad");
  auto array = [&](const std::string& text) {
    const std::string path = d.write("a.json", text);
    return error_of([&] { nova::scan_json_array(path, [](std::size_t, const JsonSpan&, std::string_view) {}); });
  };
  const std::string a = (d.path / "a.json").string();
  EXPECT_EQ(array(R"([{"t": 1},)"), a + ": malformed JSON at byte 11");
  EXPECT_EQ(array(R"([{"t": 1} {"t": 2}])"), a + ": malformed JSON at byte 11");
  EXPECT_EQ(array(R"([{"t": [1}])"), a + ": malformed JSON at byte 10");
  EXPECT_EQ(array(R"([1] [2])"), a + ": malformed JSON at byte 5");
  EXPECT_EQ(array(R"([{"t": "unterminated)"), a + ": malformed JSON at byte 21");
  EXPECT_EQ(array(""), a + ": malformed JSON at byte 1");
  EXPECT_EQ(array(R"({"t": 1})"), a + ": expected a JSON array of records");
  EXPECT_EQ(array("3"), a + ": expected a JSON array of records");
  auto object = [&](const std::string& text) {
    const std::string path = d.write("o.json", text);
    return error_of([&] {
      nova::scan_json_object(path, "results", [](const std::string&, std::string_view) {},
                             [](const std::string&, const JsonSpan&, std::string_view) {});
    });
  };
  const std::string o = (d.path / "o.json").string();
  EXPECT_EQ(object(R"({"results": {"t": [], "t": []}})"), o + ": duplicate key \"t\" in one JSON object");
  EXPECT_EQ(object(R"({"meta": 1, "meta": 2})"), o + ": duplicate key \"meta\" in one JSON object");
  EXPECT_EQ(object(R"({"meta" 1})"), o + ": malformed JSON at byte 9");
  EXPECT_EQ(object(R"({"results": {"t": []}} x)"), o + ": malformed JSON at byte 24");
  EXPECT_EQ(object(R"({"a": 1,})").rfind(o + ": malformed JSON at byte", 0), 0u);
  EXPECT_EQ(object("[1]"), o + ": expected a JSON object");
  EXPECT_NE(error_of([&] { nova::scan_json_array((d.path / "none.json").string(), [](std::size_t, const JsonSpan&, std::string_view) {}); })
                .find("none.json: cannot open file"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { nova::scan_json_array(d.path.string(), [](std::size_t, const JsonSpan&, std::string_view) {}); }),
            d.path.string() + ": is a directory, expected a file");
}

// The callback's own error passes through, and the scan stops there.
TEST(JsonSpans, TheCallbacksErrorStopsTheScan) {
  ScratchDir d("json_spans_stop");
  const std::string path = d.write("t.json", R"([{"t": 1}, {"t": 2}, {"t": 3}])");
  int seen = 0;
  const std::string e = error_of([&] {
    nova::scan_json_array(path, [&](std::size_t i, const JsonSpan&, std::string_view) {
      ++seen;
      if (i == 1) throw nova::Error("t.json: record 1: bad");
    });
  });
  EXPECT_EQ(e, "t.json: record 1: bad");
  EXPECT_EQ(seen, 2);
}
