// The manifest's hash (io/xxh64.hpp) against the reference implementation. Each test names the defect.
#include <string>

#include <gtest/gtest.h>

#include "armctl/io/xxh64.hpp"

namespace {

// 1027 bytes: 32 stripes, then an 8-byte word, no 4-byte word, three single bytes.
std::string long_input() {
  std::string s;
  for (int k = 0; k < 4; ++k)
    for (int b = 0; b < 256; ++b) s.push_back(static_cast<char>(b));
  return s + "xyz";
}

}  // namespace

// Values of XXH64(data, len, seed 0) from the reference library (Debian's libxxhash 0.8.1,
// called through its C interface), one input per branch of the algorithm: empty, the tail's
// single bytes, 4-byte word, 8-byte words, just below and at one stripe, many stripes.
// Bug caught: a wrong constant, rotation or lane order (the files' hashes would not be XXH64, so
// no other tool could check a manifest).
TEST(Xxh64, MatchesTheReferenceImplementation) {
  using armctl::io::xxh64;
  EXPECT_EQ(xxh64("", 0), 0xef46db3751d8e999ULL);
  EXPECT_EQ(xxh64("a", 1), 0xd24ec4f1a98c6e5bULL);
  EXPECT_EQ(xxh64("abc", 3), 0x44bc2cf5ad770999ULL);
  const std::string s31 = "0123456789abcdef0123456789abcde";
  EXPECT_EQ(xxh64(s31.data(), s31.size()), 0x1fdfc63febacfde7ULL);
  const std::string s32 = s31 + "f";
  EXPECT_EQ(xxh64(s32.data(), s32.size()), 0x642a94958e71e6c5ULL);
  const std::string l = long_input();
  EXPECT_EQ(xxh64(l.data(), l.size()), 0xe146cb31b65bc21aULL);
}

// Bug caught: the streamed hash depending on where the writer's buffer flushes fell (a stripe
// split across two update() calls lost or repeated bytes), so a manifest taken while writing
// would not match the file read back in other chunks.
TEST(Xxh64, AnySplitIntoUpdatesGivesTheOneShotValue) {
  const std::string l = long_input();
  for (std::size_t chunk = 1; chunk <= 70; ++chunk) {
    armctl::io::Xxh64 h;
    for (std::size_t at = 0; at < l.size(); at += chunk)
      h.update(l.data() + at, std::min(chunk, l.size() - at));
    EXPECT_EQ(h.digest(), 0xe146cb31b65bc21aULL) << "chunk " << chunk;
  }
  armctl::io::Xxh64 h;  // a digest in the middle does not disturb the state
  h.update(l.data(), 100);
  (void)h.digest();
  h.update(l.data() + 100, l.size() - 100);
  EXPECT_EQ(h.digest(), 0xe146cb31b65bc21aULL);
}
