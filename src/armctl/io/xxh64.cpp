#include "armctl/io/xxh64.hpp"

#include <bit>
#include <cstring>

namespace armctl::io {

namespace {

constexpr std::uint64_t P1 = 0x9E3779B185EBCA87ULL, P2 = 0xC2B2AE3D27D4EB4FULL,
                        P3 = 0x165667B19E3779F9ULL, P4 = 0x85EBCA77C2B2AE63ULL,
                        P5 = 0x27D4EB2F165667C5ULL;

// Little-endian loads, as the specification reads the input.
std::uint64_t read64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
  return v;
}
std::uint64_t read32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

std::uint64_t round(std::uint64_t acc, std::uint64_t input) {
  acc += input * P2;
  return std::rotl(acc, 31) * P1;
}
std::uint64_t merge_round(std::uint64_t acc, std::uint64_t v) {
  acc ^= round(0, v);
  return acc * P1 + P4;
}

// Consumes whole 32-byte stripes of [p, end); returns where it stopped.
const unsigned char* stripes(std::uint64_t v[4], const unsigned char* p, const unsigned char* end) {
  std::uint64_t v1 = v[0], v2 = v[1], v3 = v[2], v4 = v[3];
  for (; end - p >= 32; p += 32) {
    v1 = round(v1, read64(p));
    v2 = round(v2, read64(p + 8));
    v3 = round(v3, read64(p + 16));
    v4 = round(v4, read64(p + 24));
  }
  v[0] = v1, v[1] = v2, v[2] = v3, v[3] = v4;
  return p;
}

}  // namespace

Xxh64::Xxh64() : v_{P1 + P2, P2, 0, 0 - P1}, mem_{} {}

void Xxh64::update(const char* data, std::size_t n) {
  auto p = reinterpret_cast<const unsigned char*>(data);
  const unsigned char* end = p + n;
  total_ += n;
  if (mem_size_ + n < 32) {
    if (n > 0) std::memcpy(mem_ + mem_size_, p, n);
    mem_size_ += n;
    return;
  }
  if (mem_size_ > 0) {  // complete the stripe begun by an earlier call
    const std::size_t fill = 32 - mem_size_;
    std::memcpy(mem_ + mem_size_, p, fill);
    stripes(v_, mem_, mem_ + 32);
    p += fill;
    mem_size_ = 0;
  }
  p = stripes(v_, p, end);
  mem_size_ = static_cast<std::size_t>(end - p);
  if (mem_size_ > 0) std::memcpy(mem_, p, mem_size_);
}

std::uint64_t Xxh64::digest() const {
  std::uint64_t h;
  if (total_ >= 32) {
    h = std::rotl(v_[0], 1) + std::rotl(v_[1], 7) + std::rotl(v_[2], 12) + std::rotl(v_[3], 18);
    for (const auto v : v_) h = merge_round(h, v);
  } else {
    h = v_[2] + P5;  // v3 is the seed
  }
  h += total_;
  const unsigned char* p = mem_;
  const unsigned char* end = mem_ + mem_size_;
  for (; end - p >= 8; p += 8) h = std::rotl(h ^ round(0, read64(p)), 27) * P1 + P4;
  if (end - p >= 4) {
    h = std::rotl(h ^ (read32(p) * P1), 23) * P2 + P3;
    p += 4;
  }
  for (; p < end; ++p) h = std::rotl(h ^ (*p * P5), 11) * P1;
  h ^= h >> 33;
  h *= P2;
  h ^= h >> 29;
  h *= P3;
  return h ^ (h >> 32);
}

std::uint64_t xxh64(const char* p, std::size_t n) {
  Xxh64 h;
  h.update(p, n);
  return h.digest();
}

}  // namespace armctl::io
