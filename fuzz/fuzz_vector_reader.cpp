// fuzz/fuzz_vector_reader.cpp - the vector and result file readers.
//
// Feeds: the bytes, as they are, as a file, read twice through the quadcheck
// readers (quadcheck/vectors/io.hpp): once as a vector file (VectorReader),
// once as a result file (ResultReader). The file lives in a private
// temporary directory (/dev/shm when writable, else $TMPDIR or /tmp).
//
// Asserts (abort on failure):
//  * reading gives records and ends normally, or throws an InputError whose
//    what() is "<name>:<line>: <message>" with <name> the file, <line> the
//    error's line() (1 <= line <= the file's line count + 1) and a message
//    without a newline; any other exception, or a crash, is a failure;
//  * the records read (all of them, or those before the error) written with
//    the writer (VectorWriter / ResultWriter, with the provenance header read,
//    if any) read back without error, as the same number of records with
//    identical ids, counts, strings and float bits (NaN payloads, -0), and
//    the same provenance.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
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

// The private directory, made on first use and removed at exit. Held by a
// pointer that is never freed, so that it outlives the exit handler.
const std::string& work_dir() {
  static const std::string* dir = [] {
    std::string base = "/dev/shm";
    if (::access(base.c_str(), W_OK) != 0) {
      const char* t = std::getenv("TMPDIR");
      base = t && *t ? t : "/tmp";
    }
    std::string tmpl = base + "/quadcheck-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) fail(kTarget, "cannot create a directory under " + base);
    return new std::string(tmpl);
  }();
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(*dir, ec);
    });
    return true;
  }();
  (void)cleanup;
  return *dir;
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
    fail(kTarget, "cannot write " + path);
}

std::size_t line_count(const std::uint8_t* data, std::size_t size) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < size; ++k) n += data[k] == '\n';
  return n + 1;
}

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
std::vector<Record> read_all(const std::string& path, std::size_t lines, const char* as,
                             std::optional<qv::Provenance>& prov) {
  std::vector<Record> got;
  try {
    Reader r(path);
    prov = r.provenance();
    Record rec;
    while (got.size() < kMaxRecords && r.next(rec)) {
      if (r.line() < 1 || r.line() > lines)
        fail(kTarget, std::string("reading as ") + as + ": record on line " + std::to_string(r.line()) +
                          " of a file of " + std::to_string(lines) + " lines");
      got.push_back(rec);
    }
  } catch (const qv::InputError& e) {
    check_error(e, path, lines, as);
  } catch (const std::exception& e) {
    fail(kTarget, std::string("reading as ") + as + ": not an InputError: " + e.what());
  }
  return got;
}

template <typename Reader, typename Writer, typename Record>
void round_trip(const std::uint8_t* data, std::size_t size, const char* kind) {
  const std::string& dir = work_dir();
  const std::string in_path = dir + "/in.jsonl";
  const std::string out_path = dir + "/out.jsonl";
  write_file(in_path, data, size);
  std::optional<qv::Provenance> prov;
  const std::vector<Record> got = read_all<Reader, Record>(in_path, line_count(data, size), kind, prov);
  if (got.empty()) return;

  const qv::Provenance header = prov ? *prov : qv::make_provenance(kind, "fuzz_vector_reader", 0, "{}");
  try {
    Writer w(out_path, header);
    for (const Record& r : got) w.write(r);
    w.commit();
  } catch (const std::exception& e) {
    fail(kTarget, std::string("writing back ") + std::to_string(got.size()) + " " + kind + " failed: " + e.what());
  }
  std::optional<qv::Provenance> prov2;
  std::vector<Record> again;
  try {
    Reader r(out_path);
    prov2 = r.provenance();
    Record rec;
    while (r.next(rec)) again.push_back(rec);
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
  std::remove(out_path.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  round_trip<qv::VectorReader, qv::VectorWriter, qv::Vector>(data, size, "vectors");
  round_trip<qv::ResultReader, qv::ResultWriter, qv::Result>(data, size, "results");
  return 0;
}
