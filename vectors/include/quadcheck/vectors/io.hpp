// quadcheck vectors: reading and writing vector and result files.
//
// The one file format of quadcheck (JSON Lines), specified in
// docs/vector-format.md. Every tool reads and writes files through this
// header; no other code formats or parses them.
//
//  - Floats are written as "0x" + 8 upper-case hex digits, the exact binary32
//    encoding, so files round-trip bit for bit; readers also accept JSON
//    numbers (rounded to the nearest binary32).
//  - Readers stream: one line in memory at a time (plus the ids seen, for the
//    duplicate check). They read a file, or the bytes of a whole file held in
//    memory (InputBuffer): one line loop and one parser for both.
//  - Every problem with an input file is an InputError "FILE:LINE: what".
//    The readers throw it; read from memory with NoThrow, they keep it
//    instead (error()), for callers that meet bad input in every call (the
//    fuzz target): one implementation, the same errors.
//  - Writers go through AtomicWriter: the output appears complete or not at all.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "quadcheck/vectors/vector.hpp"

namespace quadcheck::vectors {

// ---- Bit-pattern text ------------------------------------------------------

inline constexpr std::size_t kBitsTextSize = 10;  // "0x" + 8 hex digits

namespace detail {
// "00" "01" ... "FF": two hex digits per byte value.
inline constexpr auto kHexPairs = [] {
  constexpr char kDigits[] = "0123456789ABCDEF";
  std::array<char, 512> t{};
  for (std::size_t b = 0; b < 256; ++b) {
    t[2 * b] = kDigits[b >> 4];
    t[2 * b + 1] = kDigits[b & 0xFu];
  }
  return t;
}();
}  // namespace detail

// Writes "0x3F800000" (upper-case digits, no terminator) into out[0..9].
constexpr void format_bits_to(std::uint32_t u, char* out) {
  out[0] = '0';
  out[1] = 'x';
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t b = (u >> (24 - 8 * k)) & 0xFFu;
    out[2 + 2 * k] = detail::kHexPairs[2 * b];
    out[3 + 2 * k] = detail::kHexPairs[2 * b + 1];
  }
}

inline std::string format_bits(std::uint32_t u) {
  std::string s(kBitsTextSize, '0');
  format_bits_to(u, s.data());
  return s;
}

namespace detail {
// Hex digit values; 0xFF for a character that is not a hex digit.
inline constexpr auto kHexValue = [] {
  std::array<std::uint8_t, 256> t{};
  for (auto& x : t) x = 0xFF;
  for (int c = 0; c < 10; ++c) t[static_cast<std::size_t>('0' + c)] = static_cast<std::uint8_t>(c);
  for (int c = 0; c < 6; ++c) {
    t[static_cast<std::size_t>('A' + c)] = static_cast<std::uint8_t>(10 + c);
    t[static_cast<std::size_t>('a' + c)] = static_cast<std::uint8_t>(10 + c);
  }
  return t;
}();
}  // namespace detail

// Parses exactly "0x" or "0X" followed by exactly 8 hex digits (either case).
// Anything else (other length, missing prefix, non-hex digit, sign, space)
// gives nullopt.
constexpr std::optional<std::uint32_t> parse_bits(std::string_view s) {
  if (s.size() != kBitsTextSize || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) return std::nullopt;
  std::uint32_t u = 0;
  std::uint32_t bad = 0;
  for (std::size_t k = 2; k < kBitsTextSize; ++k) {
    const std::uint32_t d = detail::kHexValue[static_cast<unsigned char>(s[k])];
    bad |= d;  // 0xFF has bit 4 set; every digit value is below 16
    u = (u << 4) | (d & 0xFu);
  }
  if (bad & 0xF0u) return std::nullopt;
  return u;
}

// ---- Errors ----------------------------------------------------------------

// A problem with an input file. what() is exactly "FILE:LINE: message"; LINE
// is 1-based, 0 when the problem is with the file as a whole (cannot open it).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

// ---- Lines -----------------------------------------------------------------

// One vector line, no trailing newline. Floats as bit patterns; out_init is
// always written.
std::string format_vector_line(const Vector& v);
// Appends the same to `out` (for writers that reuse one buffer).
void append_vector_line(std::string& out, const Vector& v);

// One result line, no trailing newline: id, words, status, backend, profile,
// then the decoded fields hit, t, point, normal, index for people.
std::string format_result_line(const Result& r);
void append_result_line(std::string& out, const Result& r);

// The provenance header line, no trailing newline. Throws std::invalid_argument
// if p.params is not the text of a JSON object.
std::string format_provenance_line(const Provenance& p);

// Provenance for a file made now by this build: tool_version is this build's,
// date is now (or SOURCE_DATE_EPOCH when that environment variable is set to a
// decimal count of seconds, for reproducible files).
Provenance make_provenance(std::string kind, std::string generator, std::uint64_t seed,
                           std::string params_json);

// Current date as ISO 8601 UTC, "2024-05-01T12:34:56Z" (SOURCE_DATE_EPOCH honoured).
std::string iso8601_now_utc();

// Parses one line. `file` and `line` are for the InputError. The output is
// overwritten (its buffers reused).
void parse_vector_line(std::string_view text, Vector& out, const std::string& file = "<string>",
                       std::size_t line = 1);
void parse_result_line(std::string_view text, Result& out, const std::string& file = "<string>",
                       std::size_t line = 1);

// ---- Readers ---------------------------------------------------------------

// The bytes of a whole file, in memory, for a reader, and the name its errors
// give ("NAME:LINE: message"). The bytes are not copied: they must outlive
// the reader.
struct InputBuffer {
  std::string_view data;
  std::string name = "<memory>";
};

// Asks a reader from memory to keep its InputError instead of throwing it.
struct NoThrow {};

// Common part of the readers: the line loop, the header, blank lines, the
// last-line rule, duplicate ids.
class LineReader {
 public:
  // kind: "vectors" or "results"; a header naming the other kind is an error.
  LineReader(std::string path, std::string kind);
  // Reads buffer.data as the file named buffer.name (path() is that name).
  LineReader(InputBuffer buffer, std::string kind);
  // The same, keeping the first InputError (the header's, or later
  // try_next()'s) in error() instead of throwing it.
  LineReader(InputBuffer buffer, std::string kind, NoThrow);
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  const std::string& path() const { return path_; }
  const std::optional<Provenance>& provenance() const { return provenance_; }
  // Line number of the record last returned by next() (1-based), 0 before.
  std::size_t line() const { return line_no_; }
  // Records returned so far.
  std::size_t count() const { return count_; }
  // Bytes consumed from the file so far and its size (for progress).
  std::uint64_t bytes_read() const { return bytes_read_; }
  std::uint64_t file_size() const { return file_size_; }
  // Capacity of the one line buffer the reader holds (for the streaming test).
  std::size_t line_buffer_capacity() const { return buf_.capacity(); }
  // The error that stopped the reader (exactly what the throwing calls
  // throw), or none. Once set, no more records are returned (next()
  // throws it again).
  const std::optional<InputError>& error() const { return error_; }

 protected:
  // Each of these returns false on an error, kept in error().
  // The next non-blank record line, or false at the end of the file (or an
  // error). At the end of a file without records: "FILE:LINE: no KIND in file".
  bool next_line(std::string_view& text);
  // Registers `id` of the record on line(); an error on a duplicate.
  bool check_id(const std::string& id);
  // True when the last line returned had no newline after it.
  bool last_line_unterminated() const { return unterminated_; }
  // Keeps InputError(path(), line(), message) in error(); returns false.
  bool fail(const std::string& message);
  // The record on the next line, parsed by `parse`: the one loop of both
  // readers (defined and instantiated in reader.cpp). False at the end or
  // on an error.
  template <typename Record, typename Parse>
  bool next_record(Record& rec, Parse parse);
  // The throwing calls' rule: ok, or throw the error kept (if any).
  bool or_throw(bool ok) const;

 private:
  bool read_header();
  bool read_raw_line();

  std::string path_;
  std::string kind_;
  bool in_memory_ = false;
  std::string_view mem_;     // in memory: the bytes not read yet
  std::ifstream in_;         // from a file
  std::unique_ptr<char[]> stream_buf_;
  std::string buf_;
  bool pending_ = false;  // buf_ holds a line read ahead (line 1 without a header)
  bool unterminated_ = false;
  std::size_t raw_line_ = 0;
  std::size_t line_no_ = 0;
  std::size_t count_ = 0;
  std::uint64_t bytes_read_ = 0;
  std::uint64_t file_size_ = 0;
  std::optional<Provenance> provenance_;
  std::unordered_map<std::string, std::size_t> ids_;
  std::optional<InputError> error_;
};

// Streams the vectors of a file. Opening reads the header (if any) and
// throws InputError if the file cannot be opened or the header is bad.
class VectorReader : public LineReader {
 public:
  explicit VectorReader(std::string path) : LineReader(std::move(path), "vectors") {}
  explicit VectorReader(InputBuffer buffer) : LineReader(std::move(buffer), "vectors") {}
  VectorReader(InputBuffer buffer, NoThrow t) : LineReader(std::move(buffer), "vectors", t) {}
  // Reads the next vector into v; false at the end. Throws InputError.
  bool next(Vector& v);
  // The same without throwing: false at the end or on an error (error()).
  bool try_next(Vector& v);
};

// Streams the results of a file; only the `words` of the decoded form are
// read, the fields for people are ignored.
class ResultReader : public LineReader {
 public:
  explicit ResultReader(std::string path) : LineReader(std::move(path), "results") {}
  explicit ResultReader(InputBuffer buffer) : LineReader(std::move(buffer), "results") {}
  ResultReader(InputBuffer buffer, NoThrow t) : LineReader(std::move(buffer), "results", t) {}
  bool next(Result& r);
  bool try_next(Result& r);
};

// ---- Writer ----------------------------------------------------------------

// Writes PATH.tmp.<pid> in PATH's directory; commit() flushes, closes and
// renames it to PATH. If commit() is not reached (an exception, an early
// return), the destructor removes the temporary file, so PATH is either the
// complete new file or untouched. Errors throw std::runtime_error
// "PATH: what".
class AtomicWriter {
 public:
  explicit AtomicWriter(std::string path);
  ~AtomicWriter();
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;

  void write(std::string_view text);
  // text + "\n"
  void write_line(std::string_view text);
  void commit();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }

 private:
  [[noreturn]] void fail(const std::string& what);

  std::string path_;
  std::string temp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

// Writers of vector and result files: the header, then one line per record,
// through an AtomicWriter. commit() refuses an empty set (readers reject a
// file without records).
template <typename Record>
class RecordWriter {
 public:
  RecordWriter(std::string path, const Provenance& prov);
  void write(const Record& r);
  void commit();
  std::size_t count() const { return count_; }

 private:
  AtomicWriter out_;
  std::string line_;
  std::size_t count_ = 0;
};

using VectorWriter = RecordWriter<Vector>;
using ResultWriter = RecordWriter<Result>;

}  // namespace quadcheck::vectors
