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

VectorWriter::VectorWriter(std::string path, const Provenance& prov) : out_(std::move(path)) {
  out_.write_line(format_provenance_line(prov));
}

void VectorWriter::write(const Vector& v) {
  line_.clear();
  append_vector_line(line_, v);
  line_ += '\n';
  out_.write(line_);
  ++count_;
}

void VectorWriter::commit() {
  if (count_ == 0) throw std::runtime_error(out_.path() + ": no vectors to write");
  out_.commit();
}

ResultWriter::ResultWriter(std::string path, const Provenance& prov) : out_(std::move(path)) {
  out_.write_line(format_provenance_line(prov));
}

void ResultWriter::write(const Result& r) {
  line_.clear();
  append_result_line(line_, r);
  line_ += '\n';
  out_.write(line_);
  ++count_;
}

void ResultWriter::commit() {
  if (count_ == 0) throw std::runtime_error(out_.path() + ": no results to write");
  out_.commit();
}

}  // namespace quadcheck::vectors
