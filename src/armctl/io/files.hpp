#pragma once
/// @file
/// Output files and directories. Every output is written to an unpredictable temporary name in the
/// same directory, created exclusively without following symbolic links (O_CREAT | O_EXCL |
/// O_NOFOLLOW), and renamed into place only when complete: a reader never sees a half-written file
/// under its final name, a planted link never redirects a write, and a device, FIFO or directory
/// under the final name is refused, never replaced.
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "armctl/io/xxh64.hpp"

namespace armctl::io {

/// Writes `path` as above: `body` fills a stream on the temporary file, which is renamed onto
/// `path` only when body returned and every byte was written. An exception of `body` propagates
/// (temporary removed, `path` untouched).
/// @throws InputError naming `path`: a device, FIFO or directory there, no temporary could be
///         made, a write failed, or the rename failed
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);
/// Creates an empty temporary file beside `target` (random name, O_EXCL | O_NOFOLLOW) and returns
/// its path, for a subprocess to fill before it is renamed into place with move_into_place().
std::string create_temporary(const std::string& target);
/// Renames `tmp` onto `target` (refusing a device, FIFO or directory there); removes tmp on
/// failure.
void move_into_place(const std::string& tmp, const std::string& target);
/// A file being written under a temporary name beside `target` (as write_file_atomically, but
/// filled piece by piece as a long job goes: the streamed log.csv). commit() renames it into place;
/// destroyed uncommitted (an exception, a refused run) it is removed, so nothing half-written
/// ever has the final name. Keeps the XXH64 hash of what was written (for the manifest).
class TemporaryFile {
 public:
  /// @throws InputError naming `target` as write_file_atomically does
  explicit TemporaryFile(const std::string& target);
  ~TemporaryFile();  ///< removes the temporary unless committed
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  /// Writes all of [p, p + n) (retrying short writes); InputError naming the target on failure.
  void write(const char* p, std::size_t n);
  /// Overwrites [offset, offset + n) of what was written (a header finished last) and takes the
  /// hash again from the file (reading it back once).
  /// @throws InputError naming the target when the range was not written or a write/read fails
  void rewrite(std::uint64_t offset, const char* p, std::size_t n);
  void commit();  ///< closes and renames onto the target; InputError on failure (file removed)
  /// The final name.
  const std::string& target() const { return target_; }
  /// Bytes written so far.
  std::uint64_t bytes() const { return bytes_; }
  /// XXH64 (seed 0) of the bytes written so far.
  std::uint64_t xxh64() const { return hash_.digest(); }

 private:
  void discard() noexcept;
  std::string target_, tmp_;
  int fd_ = -1;
  std::uint64_t bytes_ = 0;
  Xxh64 hash_;
};

/// Creates a directory (and parents); InputError if it exists as a file or cannot be made.
void ensure_directory(const std::string& dir);

/// Why `name` cannot become a path component (a run or figure name), or nullopt when it can:
/// 1..max_name_length characters of [A-Za-z0-9._+-], not starting with '.' or '-'.
std::optional<std::string> unsafe_name_reason(const std::string& name);

/// A file written a line at a time as a long job goes (a tune journal): opened without following
/// a symbolic link (O_APPEND | O_NOFOLLOW), refused unless a regular file, optionally cut to
/// `keep_bytes` first (a line left incomplete by a killed writer). Each append() is one write() of
/// the whole text, so a writer killed at any instant leaves every earlier line whole.
class AppendFile {
 public:
  AppendFile() = default;  ///< not open: append() fails with EBADF
  /// Opens (creating) `path`; with keep_bytes, cuts it to that length first.
  /// @throws InputError naming `path`: it cannot be opened, is not a regular file, or cannot be cut
  AppendFile(const std::string& path, std::optional<std::uint64_t> keep_bytes);
  ~AppendFile();  ///< closes the file
  ///@{
  /// Moves the open file; the source is left closed.
  AppendFile(AppendFile&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  AppendFile& operator=(AppendFile&& o) noexcept;
  ///@}
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  /// Writes all of `text` (retrying short writes); 0, or the errno of the failure.
  int append(const std::string& text) noexcept;

 private:
  int fd_ = -1;
};

/// Opens `path` for reading without following a symbolic link and without blocking (O_NOFOLLOW |
/// O_NONBLOCK); InputError unless it is a regular file. Returns the descriptor (the caller closes).
int open_regular_for_reading(const std::string& path);

/// An exclusive, advisory lock on an output directory (DIR/.armctl.lock, flock): a second writer
/// gets an InputError while the first holds it. Released when destroyed (or the process ends).
class DirLock {
 public:
  /// Takes the lock (creating DIR/.armctl.lock); does not wait.
  /// @throws InputError when the lock file cannot be opened, or another process holds the lock
  explicit DirLock(const std::string& dir);
  ~DirLock();  ///< releases the lock
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

/// A directory's outputs as one unit: begin_outputs() marks DIR/manifest.json incomplete before the
/// first file changes; write_manifest(), last, lists each output file with its size and XXH64
/// hash (manifest version 2; version 1, without a version field, had FNV-1a 64 hashes, which
/// verify_manifest() still checks). verify_manifest() refuses a directory marked incomplete (a run
/// cut short) or whose files are not the listed ones (outputs of two runs mixed); one without
/// manifest.json (made by hand) passes.
/// Marks DIR/manifest.json incomplete (before the outputs change).
/// @throws InputError when it cannot be written
void begin_outputs(const std::string& dir);
/// Writes DIR/manifest.json listing `files` (names in DIR), each read and hashed here.
/// @throws InputError when a file is missing or the manifest cannot be written
void write_manifest(const std::string& dir, const std::vector<std::string>& files);
/// The same with some files' size and hash already known (taken while writing them; the others
/// are read and hashed here).
struct FileDigest {
  std::string name;         ///< file name in the directory
  std::uint64_t bytes = 0;  ///< its size
  std::uint64_t xxh64 = 0;  ///< XXH64 (seed 0) of its bytes
};
/// write_manifest(dir, files) with the digests of `known` taken as given.
/// @throws InputError as write_manifest(dir, files)
void write_manifest(const std::string& dir, const std::vector<std::string>& files,
                    const std::vector<FileDigest>& known);
/// InputError naming the file that is missing or differs; `what` names the writer for the hint.
void verify_manifest(const std::string& dir, const std::vector<std::string>& files,
                     const std::string& what);

}  // namespace armctl::io
