#include "armctl/io/files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <streambuf>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/json.hpp"

namespace armctl::io {

namespace fs = std::filesystem;

namespace {

// A write-only stream buffer on a file descriptor that remembers the first write error.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_, buf_ + sizeof buf_); }
  bool failed() const { return failed_; }
  int error() const { return errno_; }

 protected:
  int overflow(int c) override {
    if (!flush_buffer()) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = static_cast<char>(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  bool flush_buffer() {
    const char* p = pbase();
    while (p < pptr() && !failed_) {
      const ssize_t w = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        failed_ = true;
        errno_ = w < 0 ? errno : ENOSPC;
        break;
      }
      p += w;
    }
    setp(buf_, buf_ + sizeof buf_);
    return !failed_;
  }
  int fd_;
  bool failed_ = false;
  int errno_ = 0;
  char buf_[1 << 16];
};

std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return fmt::format("{:016x}", rng());
}

// Opens a fresh temporary file beside `target`: O_EXCL | O_NOFOLLOW, a random name.
std::pair<int, fs::path> open_temporary(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path tmp = dir / (".tmp-" + random_suffix() + "-" + target.filename().string());
    const int fd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return {fd, tmp};
    if (errno != EEXIST)
      throw InputError(target.string(),
                       std::string("cannot create a file here: ") + std::strerror(errno));
  }
  throw InputError(target.string(), "cannot create a temporary file (16 names taken)");
}

// The final name must be free, a regular file or a symbolic link (rename replaces the link
// itself, never its target).
void check_replaceable(const fs::path& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw InputError(target.string(),
                     S_ISDIR(st.st_mode)
                         ? "is a directory; give a file name"
                         : "exists and is not a regular file (a device or FIFO); not replaced");
}

}  // namespace

namespace {

// The hashes a manifest may record: XXH64 (version 2, written now) and FNV-1a 64 (version 1,
// without a version field: directories written by an older armctl, still verified).
enum class Hash { xxh64, fnv1a64 };

std::uint64_t fnv1a_update(std::uint64_t h, const char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ULL;
  return h;
}

std::uint64_t hash_file(const std::string& path, Hash kind, std::uint64_t& bytes) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))  // a device or FIFO would be read forever
    throw InputError(path, fs::exists(path, ec) ? "not a regular file" : "missing");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "missing");
  Xxh64 x;
  // The offset basis version-1 manifests were written with: the standard FNV-1a 64 basis
  // 14695981039346656037 one digit short, kept so that their hashes still verify.
  std::uint64_t fnv = 1469598103934665603ULL;
  bytes = 0;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (kind == Hash::xxh64)
      x.update(buf, got);
    else
      fnv = fnv1a_update(fnv, buf, got);
    bytes += got;
  }
  return kind == Hash::xxh64 ? x.digest() : fnv;
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& body) {
  const fs::path target(path);
  check_replaceable(target);
  auto [fd, tmp] = open_temporary(target);
  FdBuf buf(fd);
  bool ok = false;
  try {
    std::ostream out(&buf);
    body(out);
    out.flush();
    ok = out.good() && !buf.failed();
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  const int err = buf.failed() ? buf.error() : 0;
  if (::close(fd) != 0) ok = false;
  if (!ok) {
    ::unlink(tmp.c_str());
    throw InputError(path,
                     std::string("write failed: ") + (err ? std::strerror(err) : "stream error"));
  }
  check_replaceable(target);
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(path,
                     std::string("cannot move the finished file into place: ") + std::strerror(e));
  }
}

std::string create_temporary(const std::string& target) {
  check_replaceable(target);
  auto [fd, tmp] = open_temporary(target);
  ::close(fd);
  return tmp.string();
}

void move_into_place(const std::string& tmp, const std::string& target) {
  try {
    check_replaceable(target);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(target,
                     std::string("cannot move the finished file into place: ") + std::strerror(e));
  }
}

TemporaryFile::TemporaryFile(const std::string& target) : target_(target) {
  check_replaceable(target);
  auto [fd, tmp] = open_temporary(target);
  fd_ = fd;
  tmp_ = tmp.string();
}

TemporaryFile::~TemporaryFile() { discard(); }

void TemporaryFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  fd_ = -1;
  tmp_.clear();
}

void TemporaryFile::write(const char* p, std::size_t n) {
  if (fd_ < 0) throw std::logic_error("TemporaryFile::write after commit");
  hash_.update(p, n);
  bytes_ += n;
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = w < 0 ? errno : ENOSPC;
      discard();
      throw InputError(target_, std::string("write failed: ") + std::strerror(e));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void TemporaryFile::rewrite(std::uint64_t offset, const char* p, std::size_t n) {
  if (fd_ < 0) throw std::logic_error("TemporaryFile::rewrite after commit");
  if (offset + n > bytes_) throw std::logic_error("TemporaryFile::rewrite past the end");
  const auto fail = [&](int e) {
    discard();
    throw InputError(target_, std::string("write failed: ") + std::strerror(e));
  };
  for (std::size_t done = 0; done < n;) {
    const ssize_t w = ::pwrite(fd_, p + done, n - done, static_cast<off_t>(offset + done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(w < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(w);
  }
  hash_ = Xxh64();
  std::vector<char> buf(1 << 20);
  for (std::uint64_t at = 0; at < bytes_;) {
    const ssize_t r = ::pread(fd_, buf.data(), buf.size(), static_cast<off_t>(at));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) fail(r < 0 ? errno : EIO);
    hash_.update(buf.data(), static_cast<std::size_t>(r));
    at += static_cast<std::uint64_t>(r);
  }
}

void TemporaryFile::commit() {
  if (fd_ < 0) throw std::logic_error("TemporaryFile::commit twice");
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) {
    const int e = errno;
    discard();
    throw InputError(target_, std::string("write failed: ") + std::strerror(e));
  }
  const std::string tmp = tmp_;
  tmp_.clear();
  move_into_place(tmp, target_);  // removes tmp on failure
}

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir, "exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create directory: " + ec.message());
}

std::optional<std::string> unsafe_name_reason(const std::string& name) {
  const double max_len = limit_value(kMaxNameLength);
  if (name.empty()) return "empty name";
  if (static_cast<double>(name.size()) > max_len)
    return limit_message(kMaxNameLength, static_cast<double>(name.size()));
  if (name[0] == '.' || name[0] == '-') return "a name must not start with '.' or '-'";
  for (unsigned char c : name)
    if (!(std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '+'))
      return fmt::format(
          "character {} is not allowed in a name (letters, digits, '.', '_', '+', '-')",
          c >= 0x20 && c < 0x7f ? "'" + std::string(1, static_cast<char>(c)) + "'"
                                : fmt::format("0x{:02x}", c));
  return std::nullopt;
}

AppendFile::AppendFile(const std::string& path, std::optional<std::uint64_t> keep_bytes) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(
        path, std::string("cannot open for appending: ") +
                  (errno == ELOOP ? "a symbolic link (not followed)" : std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, "not a regular file; not appended to");
  }
  if (keep_bytes && static_cast<std::uint64_t>(st.st_size) > *keep_bytes &&
      ::ftruncate(fd_, static_cast<off_t>(*keep_bytes)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, std::string("cannot cut the incomplete last line: ") + std::strerror(e));
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

AppendFile& AppendFile::operator=(AppendFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

int AppendFile::append(const std::string& text) noexcept {
  if (fd_ < 0) return EBADF;
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : ENOSPC;
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return 0;
}

int open_regular_for_reading(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path, errno == ENOENT  ? std::string("missing")
                           : errno == ELOOP ? std::string("a symbolic link (not followed)")
                                            : std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, "not a regular file");
  }
  return fd;
}

DirLock::DirLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".armctl.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(path,
                     std::string("cannot open the directory's lock: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir,
                     "another armctl process is writing into this directory; wait for it or choose "
                     "another --out");
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

void begin_outputs(const std::string& dir) {
  write_file_atomically((fs::path(dir) / "manifest.json").string(),
                        [](std::ostream& o) { o << "{\n  \"complete\": false\n}\n"; });
}

void write_manifest(const std::string& dir, const std::vector<std::string>& files) {
  write_manifest(dir, files, {});
}

void write_manifest(const std::string& dir, const std::vector<std::string>& files,
                    const std::vector<FileDigest>& known) {
  Json j = Json::object();
  j["complete"] = true;
  j["version"] = 2;
  j["files"] = Json::object();
  for (const auto& f : files) {
    std::uint64_t bytes = 0, h = 0;
    const auto k =
        std::find_if(known.begin(), known.end(), [&](const auto& d) { return d.name == f; });
    if (k != known.end())
      bytes = k->bytes, h = k->xxh64;
    else
      h = hash_file((fs::path(dir) / f).string(), Hash::xxh64, bytes);
    j["files"][f] = {{"bytes", bytes}, {"xxh64", fmt::format("{:016x}", h)}};
  }
  write_file_atomically((fs::path(dir) / "manifest.json").string(),
                        [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

void verify_manifest(const std::string& dir, const std::vector<std::string>& files,
                     const std::string& what) {
  const std::string mp = (fs::path(dir) / "manifest.json").string();
  const std::string hint =
      "; the directory is incomplete or mixes two runs: write it again with " + what;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(mp, ec))) return;  // made by hand or by an older armctl
  if (!fs::is_regular_file(mp, ec) || fs::file_size(mp, ec) > 1 << 20)
    throw InputError(mp, "not a regular file of at most 1 MB");
  std::ifstream in(mp);
  if (!in) throw InputError(mp, "cannot open");
  Json m;
  try {
    m = Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(mp, std::string("not valid JSON: ") + e.what());
  }
  if (!m.is_object() || !m.contains("complete") || m["complete"] != true)
    throw InputError(mp, "says the outputs were never completed" + hint);
  // Version 2 records XXH64; version 1 (no "version") FNV-1a 64. Anything else is refused.
  const bool v1 = !m.contains("version");
  if (!v1 && m["version"] != 2)
    throw InputError(mp, "has a manifest version this armctl does not know (expected 2)" + hint);
  const char* field = v1 ? "fnv1a64" : "xxh64";
  for (const auto& f : files) {
    const std::string p = (fs::path(dir) / f).string();
    if (!m.is_object() || !m.contains("files") || !m["files"].is_object() ||
        !m["files"].contains(f) || !m["files"][f].is_object())
      throw InputError(mp, "does not list " + f + hint);
    std::uint64_t bytes = 0;
    const std::string h =
        fmt::format("{:016x}", hash_file(p, v1 ? Hash::fnv1a64 : Hash::xxh64, bytes));
    const Json& e = m["files"][f];
    if (!e.contains("bytes") || !e["bytes"].is_number_unsigned() ||
        e["bytes"].get<std::uint64_t>() != bytes || !e.contains(field) || !e[field].is_string() ||
        e[field].get<std::string>() != h)
      throw InputError(p, "differs from what manifest.json records" + hint);
  }
}

}  // namespace armctl::io
