// fuzz/fuzz_vector_reader.cpp - the vector and result file readers.
//
// Feeds: the bytes, as they are, as the contents of a file named
// "fuzz-input.jsonl", read twice through the quadcheck readers
// (quadcheck/vectors/io.hpp) from memory (InputBuffer: the file readers' own
// line loop and parser, without the file): once as a vector file
// (VectorReader), once as a result file (ResultReader). The readers are
// opened with NoThrow: they keep the InputError that the throwing calls
// would throw (the same object: one implementation), so bad input, the
// common case here, costs no exception.
//
// Asserts (abort on failure):
//  * reading gives records and ends normally, or stops with an InputError
//    (error()) whose what() is "<name>:<line>: <message>" with <name> the
//    file, <line> the error's line() (1 <= line <= the file's line count + 1)
//    and a message without a newline; any exception, or a crash, is a failure;
//  * the records read (all of them, or those before the error), written as
//    RecordWriter writes a file (the provenance header read, if any, then
//    one append_*_line per record, each with its newline) and read back from
//    memory, give no error, the same number of records with identical ids,
//    counts, strings and float bits (NaN payloads, -0), and the same
//    provenance. (The file path of the readers and writers is tested by
//    tests/vectors: the bad-input tests read every case from a file and from
//    memory and require the same records and error.)
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/io.hpp"

namespace {

namespace qv = quadcheck::vectors;
namespace core = quadcheck::core;
using quadcheck::fuzz::fail;
constexpr const char* kTarget = "fuzz_vector_reader";
constexpr std::size_t kMaxRecords = 4096;
constexpr const char* kName = "fuzz-input.jsonl";

// The file's line count (newlines + 1). With memchr, not a loop over the
// bytes: every comparison the target's own code makes is traced by
// -fsanitize=fuzzer, and a per-byte loop was a fifth of the execution time.
std::size_t line_count(const std::uint8_t* data, std::size_t size) {
  std::size_t n = 1;
  const char* p = reinterpret_cast<const char*>(data);
  const char* const end = p + size;
  while ((p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p))))) {
    ++n;
    ++p;
  }
  return n;
}

void append_line(std::string& out, const qv::Vector& v) { qv::append_vector_line(out, v); }
void append_line(std::string& out, const qv::Result& r) { qv::append_result_line(out, r); }

void check_error(const qv::InputError& e, const std::string& path, std::size_t lines, const char* as) {
  const std::string what = e.what();
  const std::string prefix = path + ":" + std::to_string(e.line()) + ": ";
  if (e.file() != path || what.compare(0, prefix.size(), prefix) != 0)
    fail(kTarget, std::string("reading as ") + as + ": error does not start with \"" + prefix + "\": " + what);
  if (e.line() < 1 || e.line() > lines)
    fail(kTarget, std::string("reading as ") + as + ": line " + std::to_string(e.line()) + " outside the file (" +
                      std::to_string(lines) + " lines): " + what);
  if (what.find('\n') != std::string::npos)
    fail(kTarget, std::string("reading as ") + as + ": the message has a newline: " + what);
  if (e.message().empty() || what != prefix + e.message())
    fail(kTarget, std::string("reading as ") + as + ": what() is not file:line: message: " + what);
}

bool same(const qv::Vector& a, const qv::Vector& b) {
  if (a.id != b.id || a.num_quads != b.num_quads || a.quads.size() != b.quads.size()) return false;
  if (!core::same_words(a.ray.origin, b.ray.origin) || !core::same_words(a.ray.direction, b.ray.direction))
    return false;
  for (std::size_t x = 0; x < a.quads.size(); ++x)
    if (!core::same_words(a.quads[x], b.quads[x])) return false;
  return core::same_words(a.out_init, b.out_init);
}

bool same(const qv::Result& a, const qv::Result& b) {
  if (a.id != b.id || a.status != b.status || a.backend != b.backend || a.profile != b.profile) return false;
  if (a.geometric.has_value() != b.geometric.has_value()) return false;
  if (a.geometric && !core::same_words(*a.geometric, *b.geometric)) return false;
  return core::same_words(a.words, b.words);
}

bool same(const qv::Provenance& a, const qv::Provenance& b) {
  return a.kind == b.kind && a.generator == b.generator && a.seed == b.seed && a.tool_version == b.tool_version &&
         a.date == b.date && a.params == b.params;
}

// Reads `path` as Reader's kind; returns the records before the end or error.
template <typename Reader, typename Record>
std::vector<Record> read_all(std::string_view bytes, std::size_t lines, const char* as,
                             std::optional<qv::Provenance>& prov) {
  std::vector<Record> got;
  try {
    Reader r(qv::InputBuffer{bytes, kName}, qv::NoThrow{});
    prov = r.provenance();
    Record rec;
    while (got.size() < kMaxRecords && r.try_next(rec)) {
      if (r.line() < 1 || r.line() > lines)
        fail(kTarget, std::string("reading as ") + as + ": record on line " + std::to_string(r.line()) +
                          " of a file of " + std::to_string(lines) + " lines");
      got.push_back(rec);
    }
    if (r.error()) check_error(*r.error(), kName, lines, as);
  } catch (const std::exception& e) {
    fail(kTarget, std::string("reading as ") + as + ": an exception from a NoThrow reader: " + e.what());
  }
  return got;
}

template <typename Reader, typename Record>
void round_trip(std::string_view bytes, std::size_t lines, const char* kind) {
  std::optional<qv::Provenance> prov;
  const std::vector<Record> got = read_all<Reader, Record>(bytes, lines, kind, prov);
  if (got.empty()) return;

  // The header of a file read without one: made once per kind.
  static const qv::Provenance made = qv::make_provenance(kind, "fuzz_vector_reader", 0, "{}");
  const qv::Provenance& header = prov ? *prov : made;
  std::string written;
  try {
    written = qv::format_provenance_line(header);
    written += '\n';
    for (const Record& r : got) {
      append_line(written, r);
      written += '\n';
    }
  } catch (const std::exception& e) {
    fail(kTarget, std::string("writing back ") + std::to_string(got.size()) + " " + kind + " failed: " + e.what());
  }
  std::optional<qv::Provenance> prov2;
  std::vector<Record> again;
  try {
    Reader r(qv::InputBuffer{written, "written.jsonl"}, qv::NoThrow{});
    prov2 = r.provenance();
    Record rec;
    while (r.try_next(rec)) again.push_back(rec);
    if (r.error()) fail(kTarget, std::string("re-reading the written ") + kind + " failed: " + r.error()->what());
  } catch (const std::exception& e) {
    fail(kTarget, std::string("re-reading the written ") + kind + " failed: " + e.what());
  }
  if (again.size() != got.size())
    fail(kTarget, std::string("wrote ") + std::to_string(got.size()) + " " + kind + ", read back " +
                      std::to_string(again.size()));
  for (std::size_t k = 0; k < got.size(); ++k)
    if (!same(got[k], again[k]))
      fail(kTarget, std::string(kind) + " record " + std::to_string(k) + " (id \"" + got[k].id +
                        "\") differs after writing and re-reading");
  if (!prov2 || !same(header, *prov2))
    fail(kTarget, std::string("the provenance header of the ") + kind + " file differs after writing and re-reading");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t lines = line_count(data, size);
  round_trip<qv::VectorReader, qv::Vector>(bytes, lines, "vectors");
  round_trip<qv::ResultReader, qv::Result>(bytes, lines, "results");
  return 0;
}
