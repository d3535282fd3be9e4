// quadcheck vectors: the digest of a vector file, recorded in the header of
// the result files made from it (`params.input_digest`, docs/vector-format.md)
// so that results are never judged against another vector file.
#pragma once

#include <string>

namespace quadcheck::vectors {

// "sha256:" + 64 lower-case hex digits of the file's bytes (OpenSSL).
// Throws InputError "PATH:0: cannot open: ..." when the file cannot be read.
std::string file_digest(const std::string& path);

}  // namespace quadcheck::vectors
