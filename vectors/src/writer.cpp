// quadcheck vectors: atomic output files.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "quadcheck/vectors/io.hpp"

namespace quadcheck::vectors {
namespace {
constexpr std::size_t kWriteBuffer = std::size_t{1} << 20;
}

AtomicWriter::AtomicWriter(std::string path)
    : path_(std::move(path)), temp_(path_ + ".tmp." + std::to_string(::getpid())) {
  f_ = std::fopen(temp_.c_str(), "wb");
  if (!f_) {
    const int err = errno;
    throw std::runtime_error(path_ + ": cannot create " + temp_ + ": " + std::strerror(err));
  }
  std::setvbuf(f_, nullptr, _IOFBF, kWriteBuffer);
}

AtomicWriter::~AtomicWriter() {
  if (f_) std::fclose(f_);
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicWriter::fail(const std::string& what) {
  const int err = errno;
  if (f_) std::fclose(f_);
  f_ = nullptr;
  std::remove(temp_.c_str());
  throw std::runtime_error(path_ + ": " + what + (err ? std::string(": ") + std::strerror(err) : ""));
}

void AtomicWriter::write(std::string_view text) {
  if (!f_) throw std::logic_error(path_ + ": write after commit");
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) fail("write failed");
}

void AtomicWriter::write_line(std::string_view text) {
  write(text);
  write("\n");
}

void AtomicWriter::commit() {
  if (!f_) throw std::logic_error(path_ + ": commit twice");
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail("write failed");
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fclose(f) != 0) fail("close failed");
  errno = 0;
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) fail("cannot rename " + temp_ + " to it");
  committed_ = true;
}

namespace {
void append_line(std::string& out, const Vector& v) { append_vector_line(out, v); }
void append_line(std::string& out, const Result& r) { append_result_line(out, r); }
constexpr const char* noun(const Vector*) { return "vectors"; }
constexpr const char* noun(const Result*) { return "results"; }
}  // namespace

template <typename Record>
RecordWriter<Record>::RecordWriter(std::string path, const Provenance& prov) : out_(std::move(path)) {
  out_.write_line(format_provenance_line(prov));
}

template <typename Record>
void RecordWriter<Record>::write(const Record& r) {
  line_.clear();
  append_line(line_, r);
  line_ += '\n';
  out_.write(line_);
  ++count_;
}

template <typename Record>
void RecordWriter<Record>::commit() {
  if (count_ == 0)
    throw std::runtime_error(out_.path() + ": no " + noun(static_cast<const Record*>(nullptr)) + " to write");
  out_.commit();
}

template class RecordWriter<Vector>;
template class RecordWriter<Result>;

}  // namespace quadcheck::vectors
