// The atomic writer and the streaming reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/vectors/io.hpp"
#include "quadcheck/vectors/shard.hpp"
#include "test_util.hpp"

namespace qv = quadcheck::vectors;
using qv::testing::read_file;
using qv::testing::TempDir;
using qv::testing::write_file;
namespace fs = std::filesystem;

TEST(AtomicWriter, NothingAppearsUntilCommit) {
  TempDir dir;
  const std::string path = dir.file("out.jsonl");
  {
    qv::AtomicWriter w(path);
    EXPECT_EQ(w.temp_path(), path + ".tmp." + std::to_string(::getpid()));
    w.write_line("hello");
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(w.temp_path()));
    w.commit();
    EXPECT_FALSE(fs::exists(w.temp_path()));
  }
  EXPECT_EQ(read_file(path), "hello\n");
  EXPECT_EQ(dir.list(), std::vector<std::string>{"out.jsonl"});
}

TEST(AtomicWriter, NoFileLeftWhenNotCommitted) {
  TempDir dir;
  const std::string path = dir.file("out.jsonl");
  try {
    qv::AtomicWriter w(path);
    w.write_line("partial");
    throw std::runtime_error("job failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(dir.list().empty());
}

TEST(AtomicWriter, ExistingFileUntouchedWhenNotCommitted) {
  TempDir dir;
  const std::string path = dir.file("out.jsonl");
  write_file(path, "old\n");
  {
    qv::AtomicWriter w(path);
    w.write_line("new");
  }
  EXPECT_EQ(read_file(path), "old\n");
  EXPECT_EQ(dir.list(), std::vector<std::string>{"out.jsonl"});
  {
    qv::AtomicWriter w(path);
    w.write_line("new");
    w.commit();
  }
  EXPECT_EQ(read_file(path), "new\n");
}

TEST(AtomicWriter, UnwritableDirectoryThrows) {
  EXPECT_THROW(qv::AtomicWriter("/nonexistent/dir/out.jsonl"), std::runtime_error);
}

TEST(VectorWriter, RefusesAnEmptySet) {
  TempDir dir;
  qv::VectorWriter w(dir.file("v.jsonl"), qv::make_provenance("vectors", "test", 0, "{}"));
  EXPECT_THROW(w.commit(), std::runtime_error);
}

TEST(VectorWriter, HeaderAndVectorsReadBack) {
  TempDir dir;
  const std::string path = dir.file("v.jsonl");
  auto prov = qv::make_provenance("vectors", "test", 42, R"({"n":2})");
  {
    qv::VectorWriter w(path, prov);
    qv::Vector v;
    v.id = "one";
    w.write(v);
    v.id = "two";
    v.num_quads = -3;
    w.write(v);
    w.commit();
  }
  qv::VectorReader r(path);
  ASSERT_TRUE(r.provenance().has_value());
  EXPECT_EQ(r.provenance()->kind, "vectors");
  EXPECT_EQ(r.provenance()->generator, "test");
  EXPECT_EQ(r.provenance()->seed, 42u);
  EXPECT_EQ(r.provenance()->params, R"({"n":2})");
  EXPECT_EQ(r.provenance()->date, prov.date);
  qv::Vector v;
  ASSERT_TRUE(r.next(v));
  EXPECT_EQ(v.id, "one");
  EXPECT_EQ(r.line(), 2u);
  ASSERT_TRUE(r.next(v));
  EXPECT_EQ(v.id, "two");
  EXPECT_EQ(v.num_quads, -3);
  EXPECT_FALSE(r.next(v));
  EXPECT_EQ(r.count(), 2u);
  EXPECT_EQ(r.bytes_read(), r.file_size());
}

TEST(Provenance, DateIsIso8601UtcAndHonoursSourceDateEpoch) {
  ::setenv("SOURCE_DATE_EPOCH", "86400", 1);
  EXPECT_EQ(qv::iso8601_now_utc(), "1970-01-02T00:00:00Z");
  ::unsetenv("SOURCE_DATE_EPOCH");
  const std::string now = qv::iso8601_now_utc();
  ASSERT_EQ(now.size(), 20u);
  EXPECT_EQ(now[10], 'T');
  EXPECT_EQ(now[19], 'Z');
}

// 200k vectors (about 60 MB) stream through a reader that holds one line.
TEST(VectorReader, StreamsALargeFile) {
  TempDir dir;
  const std::string path = dir.file("big.jsonl");
  constexpr std::size_t kCount = 200000;
  {
    qv::VectorWriter w(path, qv::make_provenance("vectors", "test", 0, "{}"));
    qv::Vector v;
    v.num_quads = 1;
    v.quads.resize(1);
    for (std::size_t k = 0; k < kCount; ++k) {
      v.id = "v" + std::to_string(k);
      v.quads[0][0] = static_cast<float>(k);
      w.write(v);
    }
    w.commit();
  }
  const auto size = fs::file_size(path);
  ASSERT_GT(size, 50'000'000u);
  qv::VectorReader r(path);
  qv::Vector v;
  std::size_t n = 0;
  std::size_t max_capacity = 0;
  while (r.next(v)) {
    ASSERT_EQ(quadcheck::core::bits(v.quads[0][0]), quadcheck::core::bits(static_cast<float>(n)));
    max_capacity = std::max(max_capacity, r.line_buffer_capacity());
    ++n;
  }
  EXPECT_EQ(n, kCount);
  EXPECT_EQ(r.bytes_read(), size);
  // One line is ~300 bytes; the buffer never holds more than a line or so.
  EXPECT_LT(max_capacity, 4096u);
}

// The in-memory reader (InputBuffer) reads the bytes of a written file as the
// file reader does: same provenance, records (by encoding), lines and count;
// its errors name the buffer.
TEST(VectorReader, ReadsFromMemoryAsFromTheFile) {
  TempDir dir;
  const std::string path = dir.file("v.jsonl");
  {
    qv::VectorWriter w(path, qv::make_provenance("vectors", "test", 7, R"({"k":1})"));
    qv::Vector v;
    v.num_quads = 2;
    v.quads.resize(2);
    for (std::size_t k = 0; k < 50; ++k) {
      v.id = "m" + std::to_string(k);
      v.quads[k % 2][k % 10] = -static_cast<float>(k) / 3.0F;
      v.ray.direction[k % 3] = quadcheck::core::from_bits(0x7FC00001u + static_cast<std::uint32_t>(k));
      w.write(v);
    }
    w.commit();
  }
  const std::string bytes = read_file(path);
  qv::VectorReader f(path);
  qv::VectorReader m(qv::InputBuffer{bytes, "mem.jsonl"});
  EXPECT_EQ(m.path(), "mem.jsonl");
  ASSERT_TRUE(f.provenance() && m.provenance());
  EXPECT_EQ(f.provenance()->params, m.provenance()->params);
  EXPECT_EQ(f.provenance()->date, m.provenance()->date);
  EXPECT_EQ(m.file_size(), bytes.size());
  qv::Vector a, b;
  while (f.next(a)) {
    ASSERT_TRUE(m.next(b));
    EXPECT_EQ(qv::format_vector_line(a), qv::format_vector_line(b));
    EXPECT_EQ(f.line(), m.line());
  }
  EXPECT_FALSE(m.next(b));
  EXPECT_EQ(f.count(), 50u);
  EXPECT_EQ(m.count(), 50u);
  EXPECT_EQ(m.bytes_read(), bytes.size());
  try {
    qv::ResultReader r(qv::InputBuffer{bytes});
    FAIL() << "a vector file read as results";
  } catch (const qv::InputError& e) {
    EXPECT_STREQ(e.what(), "<memory>:1: this is a file of \"vectors\", expected \"results\"");
  }
}

// Shards (vectors/shard.hpp): K/N parsing, the partition, the header key.
TEST(Shard, ParsePartitionAndHeader) {
  EXPECT_EQ(qv::parse_shard("2/3"), (qv::Shard{2, 3}));
  for (const char* bad : {"0/3", "4/3", "3", "/3", "1/", " 1/3", "1/3 ", "-1/3", "1/0", "a/b", "1//3"})
    EXPECT_FALSE(qv::parse_shard(bad).has_value()) << bad;
  std::vector<int> in(30, 0);
  for (std::uint64_t k = 1; k <= 3; ++k) {
    const qv::Shard s{k, 3};
    for (std::uint64_t p = 0; p < in.size(); ++p) in[p] += s.holds(p);
    for (std::uint64_t i = 0; i < 10; ++i) EXPECT_TRUE(s.holds(s.position(i)));
  }
  for (int c : in) EXPECT_EQ(c, 1);
  EXPECT_EQ(qv::with_shard(R"({"a":1})", qv::Shard{}), R"({"a":1})");
  EXPECT_EQ(qv::with_shard(R"({"a":1})", qv::Shard{2, 5}), R"({"a":1,"shard":"2/5"})");
  qv::Provenance p = qv::make_provenance("vectors", "t", 0, qv::with_shard("{}", qv::Shard{2, 5}));
  EXPECT_EQ(qv::shard_of(p), (qv::Shard{2, 5}));
  EXPECT_TRUE(qv::shard_of(std::nullopt).whole());
  p.params = R"({"shard":"6/5"})";
  EXPECT_THROW(qv::shard_of(p), std::invalid_argument);
}
