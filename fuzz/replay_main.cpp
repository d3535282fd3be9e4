// fuzz/replay_main.cpp - the driver a fuzz target links when libFuzzer is not
// available (g++, or QUADCHECK_BUILD_FUZZ=OFF): it feeds every file named on
// the command line, and every regular file of every directory named (not
// recursively, in name order), to LLVMFuzzerTestOneInput once.
//
//   fuzz_kernel_diff fuzz/corpus/kernel_diff crash-1234
//
// Arguments starting with '-' are libFuzzer flags (-runs=0, -artifact_prefix=)
// and are ignored, so one command line serves both builds. Exit status: 0
// when every input ran (a failed property aborts the process before that), 1
// when no input was found (an empty or missing corpus must not pass), 2 when
// a file cannot be read.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

bool run_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.c_str());
    return false;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  // A copy in a buffer of exactly the input's size, as libFuzzer does, so that
  // AddressSanitizer sees a read past the end.
  std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::size_t ran = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (!arg.empty() && arg[0] == '-') continue;
    std::error_code ec;
    const std::filesystem::path p(arg);
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(p, ec))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        if (!run_file(f)) return 2;
        ++ran;
      }
    } else {
      if (!run_file(p)) return 2;
      ++ran;
    }
  }
  std::fprintf(stderr, "replay: %zu input%s ran, no property failed\n", ran, ran == 1 ? "" : "s");
  return ran == 0 ? 1 : 0;
}
