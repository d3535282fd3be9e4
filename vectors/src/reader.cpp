// quadcheck vectors: the streaming readers.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "parse_impl.hpp"
#include "quadcheck/vectors/io.hpp"

namespace quadcheck::vectors {
namespace {

constexpr std::size_t kStreamBuffer = std::size_t{1} << 20;

bool is_blank(std::string_view s) {
  for (const char ch : s)
    if (ch != ' ' && ch != '\t' && ch != '\r') return false;
  return true;
}

}  // namespace

LineReader::LineReader(std::string path, std::string kind)
    : path_(std::move(path)), kind_(std::move(kind)), stream_buf_(new char[kStreamBuffer]) {
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) throw InputError(path_, 0, "cannot open: is a directory");
  in_.rdbuf()->pubsetbuf(stream_buf_.get(), static_cast<std::streamsize>(kStreamBuffer));
  errno = 0;
  in_.open(path_, std::ios::in | std::ios::binary);
  if (!in_.is_open()) {
    const int err = errno;
    throw InputError(path_, 0, std::string("cannot open: ") + (err ? std::strerror(err) : "unknown error"));
  }
  const auto size = std::filesystem::file_size(path_, ec);
  file_size_ = ec ? 0 : static_cast<std::uint64_t>(size);
  or_throw(read_header());
}

LineReader::LineReader(InputBuffer buffer, std::string kind) : LineReader(std::move(buffer), std::move(kind), NoThrow{}) {
  or_throw(!error_);
}

LineReader::LineReader(InputBuffer buffer, std::string kind, NoThrow)
    : path_(std::move(buffer.name)), kind_(std::move(kind)), in_memory_(true), mem_(buffer.data) {
  file_size_ = mem_.size();
  read_header();
}

bool LineReader::fail(const std::string& message) {
  if (!error_) error_.emplace(path_, line_no_, message);
  return false;
}

bool LineReader::or_throw(bool ok) const {
  if (!ok && error_) throw *error_;
  return ok;
}

bool LineReader::read_raw_line() {
  if (in_memory_) {
    // std::getline's rule: a line ends at '\n' or at the end of the bytes;
    // nothing left is the end (a final '\n' opens no empty line).
    if (mem_.empty()) return false;
    const std::size_t nl = mem_.find('\n');
    unterminated_ = nl == std::string_view::npos;
    const std::size_t len = unterminated_ ? mem_.size() : nl;
    buf_.assign(mem_.data(), len);
    mem_.remove_prefix(unterminated_ ? len : len + 1);
  } else if (!std::getline(in_, buf_)) {
    if (in_.bad()) {
      line_no_ = raw_line_ + 1;
      return fail("read error");
    }
    return false;
  } else {
    unterminated_ = in_.eof();
  }
  ++raw_line_;
  bytes_read_ += buf_.size() + (unterminated_ ? 0 : 1);
  if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
  return true;
}

bool LineReader::read_header() {
  if (!read_raw_line()) return !error_;
  if (!detail::looks_like_header(buf_)) {
    pending_ = true;
    return true;
  }
  line_no_ = raw_line_;
  Provenance p;
  if (auto e = detail::parse_header(buf_, p)) {
    if (e->syntax && unterminated_) return fail("truncated last line (no newline at end of file): " + e->message);
    return fail(e->message);
  }
  if (p.kind != kind_)
    return fail("this is a file of " + detail::json_quoted(p.kind) + ", expected \"" + kind_ + "\"");
  provenance_ = std::move(p);
  return true;
}

bool LineReader::next_line(std::string_view& text) {
  if (error_) return false;
  for (;;) {
    if (pending_) {
      pending_ = false;
    } else if (!read_raw_line()) {
      if (!error_ && count_ == 0) {
        line_no_ = raw_line_ == 0 ? 1 : raw_line_;
        fail(raw_line_ == 0 ? "no " + kind_ + " in file (it is empty)" : "no " + kind_ + " in file");
      }
      return false;
    }
    if (is_blank(buf_)) continue;
    line_no_ = raw_line_;
    text = buf_;
    return true;
  }
}

bool LineReader::check_id(const std::string& id) {
  const auto [it, inserted] = ids_.try_emplace(id, line_no_);
  if (!inserted)
    return fail("duplicate id " + detail::json_quoted(id) + " (first on line " + std::to_string(it->second) + ")");
  ++count_;
  return true;
}

template <typename Record, typename Parse>
bool LineReader::next_record(Record& rec, Parse parse) {
  std::string_view text;
  if (!next_line(text)) return false;
  if (auto e = parse(text, rec)) {
    if (e->syntax && last_line_unterminated())
      return fail("truncated last line (no newline at end of file): " + e->message);
    return fail(e->message);
  }
  return check_id(rec.id);
}

bool VectorReader::try_next(Vector& v) { return next_record(v, detail::parse_vector); }
bool VectorReader::next(Vector& v) { return or_throw(try_next(v)); }

bool ResultReader::try_next(Result& r) { return next_record(r, detail::parse_result); }
bool ResultReader::next(Result& r) { return or_throw(try_next(r)); }

}  // namespace quadcheck::vectors
