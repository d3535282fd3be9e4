// Every kind of bad input gives one InputError "FILE:LINE: what", never a crash.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "quadcheck/vectors/io.hpp"
#include "test_util.hpp"

namespace qv = quadcheck::vectors;
using qv::testing::TempDir;
using qv::testing::write_file;

namespace {

const std::string kGood = R"({"id":"g","num_quads":0,"ray":[0,0,0,0,0,1],"quads":[]})";
const std::string kQuad = R"(["0x3F800000",0,0,0,1,0,0,1,0,-1])";

// A well-formed vector line with one field replaced: `field` is the full
// `"key":value` text; empty `field` drops nothing.
std::string line_with(const std::string& id, const std::string& num, const std::string& ray,
                      const std::string& quads, const std::string& extra = "") {
  return "{\"id\":\"" + id + "\",\"num_quads\":" + num + ",\"ray\":" + ray + ",\"quads\":" + quads + extra + "}";
}

// Reads the whole of `content` with Reader, from a file and from memory
// (InputBuffer named as the file): both must give the same records, lines and
// error. Returns the error's what() without the directory (or "no error").
template <typename Reader, typename Record>
std::string read_error(const std::string& content, const std::string& name) {
  TempDir dir;
  const std::string path = dir.file(name);
  write_file(path, content);
  auto drain = [&](auto make) {
    std::string what = "no error";
    std::vector<std::pair<std::string, std::size_t>> seen;
    try {
      Reader r = make();
      Record rec;
      while (r.next(rec)) seen.emplace_back(rec.id, r.line());
      EXPECT_EQ(r.bytes_read(), content.size());
    } catch (const qv::InputError& e) {
      what = e.what();
      EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
      EXPECT_EQ(what, e.file() + ":" + std::to_string(e.line()) + ": " + e.message());
      what = what.substr(dir.path().string().size() + 1);
    }
    return std::make_pair(what, seen);
  };
  const auto from_file = drain([&] { return Reader(path); });
  const auto from_memory = drain([&] { return Reader(qv::InputBuffer{content, path}); });
  EXPECT_EQ(from_file.first, from_memory.first) << "file and memory readers disagree";
  EXPECT_EQ(from_file.second, from_memory.second) << "file and memory readers disagree";
  // The reader that keeps its error (NoThrow) must stop at the same record
  // with the very error the throwing one throws, and throw nothing.
  std::string kept = "no error";
  std::vector<std::pair<std::string, std::size_t>> kept_seen;
  try {
    Reader r(qv::InputBuffer{content, path}, qv::NoThrow{});
    Record rec;
    while (r.try_next(rec)) kept_seen.emplace_back(rec.id, r.line());
    EXPECT_FALSE(r.try_next(rec)) << "a reader that stopped gave another record";
    if (r.error()) {
      kept = std::string(r.error()->what()).substr(dir.path().string().size() + 1);
      EXPECT_EQ(r.error()->what(), r.error()->file() + ":" + std::to_string(r.error()->line()) + ": " + r.error()->message());
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "a NoThrow reader threw: " << e.what();
  }
  EXPECT_EQ(kept, from_file.first) << "the NoThrow reader disagrees";
  EXPECT_EQ(kept_seen, from_file.second) << "the NoThrow reader disagrees";
  return from_file.first;
}

std::string vector_error(const std::string& content, const std::string& name = "v.jsonl") {
  return read_error<qv::VectorReader, qv::Vector>(content, name);
}

std::string result_error(const std::string& content) {
  return read_error<qv::ResultReader, qv::Result>(content, "r.jsonl");
}

const std::string kRay = "[0,0,0,0,0,1]";

}  // namespace

TEST(BadInput, MalformedJson) {
  const std::string e = vector_error(kGood + "\n" + R"({"id":"a",,})" + "\n");
  EXPECT_EQ(e.rfind("v.jsonl:2: malformed JSON: column 11: syntax error", 0), 0u) << e;
  EXPECT_EQ(vector_error("not json\n").rfind("v.jsonl:1: malformed JSON: ", 0), 0u);
  EXPECT_EQ(vector_error(kGood + " x\n").rfind("v.jsonl:1: malformed JSON: ", 0), 0u);  // trailing garbage
  EXPECT_EQ(vector_error(kGood + kGood + "\n").rfind("v.jsonl:1: malformed JSON: ", 0), 0u);  // two on a line
}

TEST(BadInput, NotAnObject) {
  EXPECT_EQ(vector_error("[1,2]\n"), "v.jsonl:1: a vector line must be a JSON object");
  EXPECT_EQ(vector_error("5\n"), "v.jsonl:1: a vector line must be a JSON object");
}

TEST(BadInput, WrongCounts) {
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,0,0,0,0]", "[]") + "\n"),
            "v.jsonl:1: \"ray\" has 5 values, needs 6");
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,0,0,0,0,0,0]", "[]") + "\n"),
            "v.jsonl:1: \"ray\" has more than 6 values");
  EXPECT_EQ(vector_error(line_with("a", "2", kRay, "[" + kQuad + ",[1,2,3,4,5,6,7,8,9]]") + "\n"),
            "v.jsonl:1: \"quads\"[1] has 9 values, needs 10");
  EXPECT_EQ(vector_error(line_with("a", "1", kRay, "[[1,2,3,4,5,6,7,8,9,10,11]]") + "\n"),
            "v.jsonl:1: \"quads\"[0] has more than 10 values");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]", ",\"out_init\":[0,0,0,0,0,0,0]") + "\n"),
            "v.jsonl:1: \"out_init\" has 7 values, needs 8");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]", ",\"out_init\":[0,0,0,0,0,0,0,0,0]") + "\n"),
            "v.jsonl:1: \"out_init\" has more than 8 values");
}

TEST(BadInput, BadHex) {
  auto ray = [](const std::string& s) { return "[0,0,\"" + s + "\",0,0,1]"; };
  EXPECT_EQ(vector_error(line_with("a", "0", ray("0x3F80000"), "[]") + "\n"),
            "v.jsonl:1: \"ray\"[2]: bad float string \"0x3F80000\": need \"0x\" and exactly 8 hex digits");
  EXPECT_EQ(vector_error(line_with("a", "0", ray("0x3F8000000"), "[]") + "\n"),
            "v.jsonl:1: \"ray\"[2]: bad float string \"0x3F8000000\": need \"0x\" and exactly 8 hex digits");
  EXPECT_EQ(vector_error(line_with("a", "0", ray("0x3F80000G"), "[]") + "\n"),
            "v.jsonl:1: \"ray\"[2]: bad float string \"0x3F80000G\": need \"0x\" and exactly 8 hex digits");
  EXPECT_EQ(vector_error(line_with("a", "0", ray("3F800000"), "[]") + "\n"),
            "v.jsonl:1: \"ray\"[2]: bad float string \"3F800000\": need \"0x\" and exactly 8 hex digits");
  EXPECT_EQ(vector_error(line_with("a", "0", ray("1.5"), "[]") + "\n"),
            "v.jsonl:1: \"ray\"[2]: bad float string \"1.5\": need \"0x\" and exactly 8 hex digits");
  EXPECT_EQ(vector_error(line_with("a", "1", kRay, R"([[0,0,0,0,0,0,0,"nan",0,0]])") + "\n"),
            "v.jsonl:1: \"quads\"[0][7]: bad float string \"nan\": need \"0x\" and exactly 8 hex digits");
}

TEST(BadInput, NumbersBeyondFloatRange) {
  EXPECT_EQ(vector_error(line_with("a", "1", kRay, "[[0,0,0,1e39,0,0,0,0,0,0]]") + "\n"),
            "v.jsonl:1: \"quads\"[0][3]: number 1e39 is beyond the float range");
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,-3.5e38,0,0,0,1]", "[]") + "\n"),
            "v.jsonl:1: \"ray\"[1]: number -3.5e38 is beyond the float range");
  // The midpoint between max finite and 2^128 rounds (to even) to infinity.
  EXPECT_EQ(vector_error(line_with("a", "0", "[340282356779733661637539395458142568448,0,0,0,0,1]", "[]") + "\n"),
            "v.jsonl:1: \"ray\"[0]: number 340282356779733661637539395458142568448 is beyond the float range");
  // Beyond double too: reported by the JSON parser, same place.
  const std::string e = vector_error(line_with("a", "0", kRay, "[]", ",\"out_init\":[0,0,0,0,0,1e400,0,0]") + "\n");
  EXPECT_EQ(e.rfind("v.jsonl:1: \"out_init\"[5]: number is beyond the float range", 0), 0u) << e;
}

TEST(BadInput, WrongTypes) {
  const std::string f = "expected a float (a number or \"0x\" + 8 hex digits), got ";
  EXPECT_EQ(vector_error(line_with("a", "0", "[true,0,0,0,0,1]", "[]") + "\n"), "v.jsonl:1: \"ray\"[0]: " + f + "true");
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,null,0,0,0,1]", "[]") + "\n"), "v.jsonl:1: \"ray\"[1]: " + f + "null");
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,0,{},0,0,1]", "[]") + "\n"), "v.jsonl:1: \"ray\"[2]: " + f + "an object");
  EXPECT_EQ(vector_error(line_with("a", "0", "[0,0,[1],0,0,1]", "[]") + "\n"), "v.jsonl:1: \"ray\"[2]: " + f + "an array");
  EXPECT_EQ(vector_error(line_with("a", "1", kRay, "[[0,0,0,0,0,0,0,0,0,false]]") + "\n"),
            "v.jsonl:1: \"quads\"[0][9]: " + f + "false");
  EXPECT_EQ(vector_error(line_with("a", "1", kRay, "[5]") + "\n"),
            "v.jsonl:1: \"quads\"[0] must be an array of 10 floats, got a number");
  EXPECT_EQ(vector_error(line_with("a", "0", "\"0x00000000\"", "[]") + "\n"),
            "v.jsonl:1: \"ray\" must be an array of 6 floats, got a string");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "{}") + "\n"),
            "v.jsonl:1: \"quads\" must be an array of arrays of 10 floats, got an object");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]", ",\"out_init\":0") + "\n"),
            "v.jsonl:1: \"out_init\" must be an array of 8 floats, got a number");
  EXPECT_EQ(vector_error(R"({"id":7,"num_quads":0,"ray":[0,0,0,0,0,1],"quads":[]})" "\n"),
            "v.jsonl:1: \"id\" must be a non-empty string, got a number");
  EXPECT_EQ(vector_error(line_with("", "0", kRay, "[]") + "\n"), "v.jsonl:1: \"id\" must be a non-empty string");
  EXPECT_EQ(vector_error(line_with("a", "\"3\"", kRay, "[]") + "\n"),
            "v.jsonl:1: \"num_quads\" must be an integer, got a string");
  EXPECT_EQ(vector_error(line_with("a", "2.0", kRay, "[]") + "\n"),
            "v.jsonl:1: \"num_quads\" must be an integer in the int32 range, got 2.0");
  EXPECT_EQ(vector_error(line_with("a", "2147483648", kRay, "[]") + "\n"),
            "v.jsonl:1: \"num_quads\" must be an integer in the int32 range");
  EXPECT_EQ(vector_error(line_with("a", "-2147483649", kRay, "[]") + "\n"),
            "v.jsonl:1: \"num_quads\" must be an integer in the int32 range");
}

TEST(BadInput, Keys) {
  EXPECT_EQ(vector_error(R"({"id":"a","num_quads":0,"quads":[]})" "\n"), "v.jsonl:1: missing key \"ray\"");
  EXPECT_EQ(vector_error(R"({"num_quads":0,"ray":[0,0,0,0,0,1],"quads":[]})" "\n"), "v.jsonl:1: missing key \"id\"");
  EXPECT_EQ(vector_error(R"({"id":"a","ray":[0,0,0,0,0,1],"quads":[]})" "\n"), "v.jsonl:1: missing key \"num_quads\"");
  EXPECT_EQ(vector_error(R"({"id":"a","num_quads":0,"ray":[0,0,0,0,0,1]})" "\n"), "v.jsonl:1: missing key \"quads\"");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]", ",\"out_int\":[0,0,0,0,0,0,0,0]") + "\n"),
            "v.jsonl:1: unknown key \"out_int\"");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]", ",\"ray\":[0,0,0,0,0,1]") + "\n"),
            "v.jsonl:1: key \"ray\" given twice");
}

TEST(BadInput, CountDisagreesWithQuads) {
  EXPECT_EQ(vector_error(line_with("a", "2", kRay, "[" + kQuad + "]") + "\n"),
            "v.jsonl:1: num_quads is 2 but \"quads\" has 1 entry");
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[" + kQuad + "," + kQuad + "]") + "\n"),
            "v.jsonl:1: num_quads is 0 but \"quads\" has 2 entries");
  EXPECT_EQ(vector_error(line_with("a", "-1", kRay, "[" + kQuad + "]") + "\n"),
            "v.jsonl:1: num_quads is -1 but \"quads\" has 1 entry (a negative count needs an empty list)");
  // Allowed: negative with an empty list, and more than 50 with that many.
  EXPECT_EQ(vector_error(line_with("a", "-1", kRay, "[]") + "\n"), "no error");
  std::string many = "[";
  for (int k = 0; k < 51; ++k) many += (k ? "," : "") + kQuad;
  EXPECT_EQ(vector_error(line_with("a", "51", kRay, many + "]") + "\n"), "no error");
}

TEST(BadInput, TruncatedLastLine) {
  const std::string half = kGood.substr(0, 30);
  const std::string e = vector_error(line_with("a", "0", kRay, "[]") + "\n" + half);
  EXPECT_EQ(e.rfind("v.jsonl:2: truncated last line (no newline at end of file): malformed JSON: ", 0), 0u) << e;
  // The same text with a newline is just malformed.
  const std::string e2 = vector_error(line_with("a", "0", kRay, "[]") + "\n" + half + "\n");
  EXPECT_EQ(e2.rfind("v.jsonl:2: malformed JSON: ", 0), 0u) << e2;
  // A last line without a newline that parses is fine.
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]") + "\n" + kGood), "no error");
  // Well-formed but wrong, without a newline: the real problem is reported.
  EXPECT_EQ(vector_error(line_with("a", "0", "[0]", "[]")), "v.jsonl:1: \"ray\" has 1 values, needs 6");
}

TEST(BadInput, EmptyAndMissingFiles) {
  EXPECT_EQ(vector_error(""), "v.jsonl:1: no vectors in file (it is empty)");
  EXPECT_EQ(vector_error("\n\n  \n"), "v.jsonl:3: no vectors in file");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"vectors"}})" "\n"), "v.jsonl:1: no vectors in file");
  try {
    qv::VectorReader r("/nonexistent/dir/v.jsonl");
    FAIL() << "opened a missing file";
  } catch (const qv::InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/v.jsonl:0: cannot open: No such file or directory");
    EXPECT_EQ(e.line(), 0u);
  }
  TempDir dir;
  try {
    qv::VectorReader r(dir.path().string());
    FAIL() << "opened a directory";
  } catch (const qv::InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ":0: cannot open: is a directory");
  }
}

TEST(BadInput, DuplicateIds) {
  EXPECT_EQ(vector_error(line_with("a", "0", kRay, "[]") + "\n" + line_with("b", "0", kRay, "[]") + "\n" +
                         line_with("a", "0", kRay, "[]") + "\n"),
            "v.jsonl:3: duplicate id \"a\" (first on line 1)");
}

TEST(BadInput, BlankLinesAreSkippedButCounted) {
  const std::string e = vector_error("\n" + kGood + "\n\n \t\r\n" + line_with("b", "0", "[0]", "[]") + "\n");
  EXPECT_EQ(e, "v.jsonl:5: \"ray\" has 1 values, needs 6");
  // CRLF line ends are accepted.
  EXPECT_EQ(vector_error(kGood + "\r\n" + line_with("b", "0", kRay, "[]") + "\r\n"), "no error");
}

TEST(BadInput, Headers) {
  EXPECT_EQ(vector_error(kGood + "\n" + R"({"quadcheck":{"kind":"vectors"}})" "\n"),
            "v.jsonl:2: a provenance header (\"quadcheck\") is allowed only on line 1");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"results"}})" "\n" + kGood + "\n"),
            "v.jsonl:1: this is a file of \"results\", expected \"vectors\"");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"generator":"x"}})" "\n" + kGood + "\n"),
            "v.jsonl:1: bad provenance header: \"kind\" must be a string");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"vectors","seed":-1}})" "\n" + kGood + "\n"),
            "v.jsonl:1: bad provenance header: \"seed\" must be an unsigned integer");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"vectors","params":[]}})" "\n" + kGood + "\n"),
            "v.jsonl:1: bad provenance header: \"params\" must be an object");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"vectors"},"id":"x"})" "\n" + kGood + "\n"),
            "v.jsonl:1: bad provenance header: must be {\"quadcheck\": {...}} alone");
  EXPECT_EQ(vector_error(R"({"quadcheck":{"kind":"vec)" "\n" + kGood + "\n").rfind("v.jsonl:1: malformed JSON: ", 0), 0u);
}

// Header lines are read by a SAX handler (vectors/src/parse.cpp) that must
// answer as a DOM would: a repeated key's last value counts (a later
// "quadcheck" object replaces the earlier one whole), keys it does not know
// and their nested values are ignored, "params" keeps the DOM's text (keys
// sorted, the last of a repeated key), and the checks run in a fixed order
// (alone, kind, generator, tool_version, date, seed, params).
TEST(BadInput, HeadersAsTheDomReadsThem) {
  auto header = [](const std::string& line) {
    const std::string content = line + "\n" + kGood + "\n";
    qv::VectorReader r(qv::InputBuffer{content, "v.jsonl"});
    EXPECT_TRUE(r.provenance().has_value());
    const qv::Provenance p = r.provenance().value_or(qv::Provenance{});
    return p.kind + "|" + p.generator + "|" + std::to_string(p.seed) + "|" + p.tool_version + "|" + p.date + "|" +
           p.params;
  };
  auto bad = [](const std::string& line) { return vector_error(line + "\n" + kGood + "\n"); };
  const std::string pre = "v.jsonl:1: bad provenance header: ";
  EXPECT_EQ(header(R"({"quadcheck":{"kind":"results"},"quadcheck":{"kind":"vectors","seed":3}})"), "vectors||3|||{}");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors"},"quadcheck":5})"), pre + "must be {\"quadcheck\": {...}} alone");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors"},"x":{"quadcheck":1}})"), pre + "must be {\"quadcheck\": {...}} alone");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","kind":7}})"), pre + "\"kind\" must be a string");
  EXPECT_EQ(bad(R"({"quadcheck":{}})"), pre + "\"kind\" must be a string");
  EXPECT_EQ(header(R"({"quadcheck":{"kind":7,"kind":"vectors","generator":"g","generator":"h"}})"), "vectors|h|0|||{}");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","seed":1,"seed":2.0}})"), pre + "\"seed\" must be an unsigned integer");
  EXPECT_EQ(header(R"({"quadcheck":{"kind":"vectors","seed":18446744073709551615}})"),
            "vectors||18446744073709551615|||{}");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","seed":18446744073709551616}})"),
            pre + "\"seed\" must be an unsigned integer");
  EXPECT_EQ(header(R"({"quadcheck":{"kind":"vectors","params":{"b":[1,{"c":true}],"a":null,"b":2.50}}})"),
            R"(vectors||0|||{"a":null,"b":2.5})");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","params":{"x":1},"params":[]}})"), pre + "\"params\" must be an object");
  EXPECT_EQ(header(R"({"quadcheck":{"kind":"vectors","other":{"kind":5,"params":3},"date":"d"}})"), "vectors||0||d|{}");
  // The order: kind, generator (before date), seed before params.
  EXPECT_EQ(bad(R"({"quadcheck":{"generator":5,"kind":"vectors"}})"), pre + "\"generator\" must be a string");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","date":null,"generator":[]}})"), pre + "\"generator\" must be a string");
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":"vectors","seed":-1,"params":[]}})"), pre + "\"seed\" must be an unsigned integer");
  // Malformed JSON after a semantic error is still malformed JSON.
  EXPECT_EQ(bad(R"({"quadcheck":{"kind":5,"params":{}} ,})").rfind("v.jsonl:1: malformed JSON: ", 0), 0u);
}

TEST(BadInput, Results) {
  const std::string w8 = R"(["0x3F800000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000"])";
  auto res = [](const std::string& id, const std::string& words, const std::string& status) {
    return "{\"id\":\"" + id + "\",\"words\":" + words + ",\"status\":\"" + status +
           "\",\"backend\":\"core\",\"profile\":\"intended\"}\n";
  };
  EXPECT_EQ(result_error(res("a", w8, "ok") + res("b", w8, "num_quads_above_50")), "no error");
  EXPECT_EQ(result_error(res("a", w8, "ok") + res("b", w8, "fine")), "r.jsonl:2: unknown status \"fine\"");
  EXPECT_EQ(result_error(res("a", R"(["0x3F800000"])", "ok")), "r.jsonl:1: \"words\" has 1 values, needs 8");
  EXPECT_EQ(result_error(res("a", R"([1,2,3,4,5,6,7,8])", "ok")),
            "r.jsonl:1: \"words\"[0]: need \"0x\" and exactly 8 hex digits, got a number");
  EXPECT_EQ(result_error(res("a", w8, "ok") + res("a", w8, "ok")), "r.jsonl:2: duplicate id \"a\" (first on line 1)");
  EXPECT_EQ(result_error(R"({"id":"a","status":"ok","backend":"core","profile":""})" "\n"),
            "r.jsonl:1: missing key \"words\"");
  EXPECT_EQ(result_error(""), "r.jsonl:1: no results in file (it is empty)");
  EXPECT_EQ(result_error(R"({"quadcheck":{"kind":"vectors"}})" "\n" + res("a", w8, "ok")),
            "r.jsonl:1: this is a file of \"vectors\", expected \"results\"");
  EXPECT_EQ(result_error(res("a", w8, "ok").substr(0, 20)).rfind("r.jsonl:1: truncated last line (no newline at end of file): ", 0), 0u);
}

// Result lines are read by a SAX handler (vectors/src/parse.cpp) that must
// answer as a DOM would: a repeated key's last value counts, unknown keys and
// their nested values are ignored, malformed JSON anywhere wins over a
// semantic error earlier on the line, and the keys are checked in a fixed
// order (id, words, geometric, status, backend, profile).
TEST(BadInput, ResultLinesAsTheDomReadsThem) {
  const std::string w8 = R"(["0x3F800000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000","0x00000000"])";
  const std::string tail = R"(,"status":"ok","backend":"core","profile":"p"})" "\n";
  auto line = [&](const std::string& head) { return "{" + head + tail; };
  // The last of a repeated key counts, for strings, words and geometric.
  EXPECT_EQ(result_error(line(R"("id":"","id":"a","words":)" + w8)), "no error");
  EXPECT_EQ(result_error(line(R"("id":"a","id":"","words":)" + w8)),
            "r.jsonl:1: \"id\" must be a non-empty string, got an empty string");
  EXPECT_EQ(result_error(line(R"("id":"a","words":[1],"words":)" + w8)), "no error");
  EXPECT_EQ(result_error(line(R"("id":"a","words":)" + w8 + R"(,"words":{"x":1})")),
            "r.jsonl:1: \"words\" must be an array of 8 bit-pattern strings, got an object");
  EXPECT_EQ(result_error(line(R"("id":"a","words":)" + w8 + R"(,"geometric":{"words":)" + w8 +
                              R"(},"geometric":{"other":1})")),
            "r.jsonl:1: missing key \"geometric\".\"words\"");
  EXPECT_EQ(result_error(line(R"("id":"a","words":)" + w8 + R"(,"geometric":[],"geometric":{"words":)" + w8 + "}")),
            "no error");
  // Unknown keys, nested values and the order of keys do not matter.
  EXPECT_EQ(result_error(R"({"x":{"id":"b","words":[[1]],"y":[{"z":null}]},"profile":"","backend":"core",)"
                         R"("status":"ok","words":)" + w8 + R"(,"id":"a"})" "\n"),
            "no error");
  // Element types and texts in the messages; elements past the eighth.
  EXPECT_EQ(result_error(line(R"("id":"a","words":["0x3F800000",[1,2],3,4,5,6,7,8])")),
            "r.jsonl:1: \"words\"[1]: need \"0x\" and exactly 8 hex digits, got an array");
  EXPECT_EQ(result_error(line(R"("id":"a","words":["0x3F800000","0x3F80000","0x3F800000",{},5,6,7,8])")),
            "r.jsonl:1: \"words\"[1]: need \"0x\" and exactly 8 hex digits, got \"0x3F80000\"");
  EXPECT_EQ(result_error(line(R"("id":"a","words":["0x3F800000",1,2,3,4,5,6,7,8,null])")),
            "r.jsonl:1: \"words\" has 10 values, needs 8");
  EXPECT_EQ(result_error(line(R"("id":"a","words":)" + w8 + R"(,"geometric":{"words":[true,1,2,3,4,5,6,7]})")),
            "r.jsonl:1: \"geometric\".\"words\"[0]: need \"0x\" and exactly 8 hex digits, got a boolean");
  EXPECT_EQ(result_error(line(R"("id":"a","words":)" + w8 + R"(,"geometric":"x")")),
            "r.jsonl:1: \"geometric\" must be an object, got a string");
  // The order of the checks: id before words, words before status, ...
  EXPECT_EQ(result_error(R"({"words":7,"id":5})" "\n"), "r.jsonl:1: \"id\" must be a non-empty string, got a number");
  EXPECT_EQ(result_error(R"({"id":"a","words":null,"status":1})" "\n"),
            "r.jsonl:1: \"words\" must be an array of 8 bit-pattern strings, got null");
  EXPECT_EQ(result_error(R"({"id":"a","words":)" + w8 + R"(,"status":"ok","backend":"core","profile":[]})" "\n"),
            "r.jsonl:1: \"profile\" must be a string, got an array");
  EXPECT_EQ(result_error(R"({"id":"a","words":)" + w8 + R"(,"status":"ok","backend":"","profile":""})" "\n"),
            "r.jsonl:1: \"backend\" must be a non-empty string, got an empty string");
  EXPECT_EQ(result_error(R"({"id":"a","words":)" + w8 + R"(,"status":"ok","profile":""})" "\n"),
            "r.jsonl:1: missing key \"backend\"");
  EXPECT_EQ(result_error(R"({"id":"a","quadcheck":1})" "\n"),
            "r.jsonl:1: a provenance header (\"quadcheck\") is allowed only on line 1");
  EXPECT_EQ(result_error("[1,{\"id\":\"a\"}]\n"), "r.jsonl:1: a result line must be a JSON object");
  EXPECT_EQ(result_error("\"id\"\n"), "r.jsonl:1: a result line must be a JSON object");
  // Malformed JSON after a semantic error is still malformed JSON.
  const std::string e = result_error(R"({"id":5,"words":[1],"x":[})" "\n");
  EXPECT_EQ(e.rfind("r.jsonl:1: malformed JSON: ", 0), 0u) << e;
  EXPECT_EQ(result_error("{\"id\":\"a\"} {}\n").rfind("r.jsonl:1: malformed JSON: ", 0), 0u);
}

// Every prefix of a real line, and every one-byte mutation of it, either parses
// or throws InputError (run under ASan+UBSan too: no crash, no UB).
TEST(BadInput, PrefixesAndMutationsNeverCrash) {
  qv::Vector v;
  v.id = "m";
  v.num_quads = 2;
  v.quads.resize(2);
  v.quads[0][3] = 1.5F;
  const std::string canonical = qv::format_vector_line(v);
  const std::string decimal = R"({"id":"d","num_quads":1,"ray":[0,0,-5,0,0,1e0],"quads":[[1,0,0,0,1,0,0,1,0,-1]],"out_init":[0,0,0,0,0,0,0,"0x80000000"]})";
  std::size_t errors = 0, parsed = 0;
  for (const std::string& line : {canonical, decimal}) {
    for (std::size_t n = 0; n < line.size(); ++n) {
      qv::Vector out;
      EXPECT_THROW(qv::parse_vector_line(line.substr(0, n), out), qv::InputError) << n;
    }
    for (std::size_t k = 0; k < line.size(); ++k) {
      for (const char ch : {'"', ']', '[', '}', '0', 'x', 'F', '-', '.', 'e', ',', ' ', '\0', '\xFF'}) {
        std::string m = line;
        m[k] = ch;
        qv::Vector out;
        try {
          qv::parse_vector_line(m, out);
          ++parsed;
        } catch (const qv::InputError&) {
          ++errors;
        }
      }
    }
  }
  EXPECT_GT(errors, 0u);
  EXPECT_GT(parsed, 0u);  // e.g. a hex digit changed to '0' still parses
}
