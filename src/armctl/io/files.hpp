#pragma once
// Output files and directories. Every output is written to an unpredictable temporary name in the
// same directory, created exclusively without following symbolic links (O_CREAT | O_EXCL |
// O_NOFOLLOW), and renamed into place only when complete: a reader never sees a half-written file
// under its final name, a planted link never redirects a write, and a device, FIFO or directory
// under the final name is refused, never replaced.
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace armctl::io {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);
// Creates an empty temporary file beside `target` (random name, O_EXCL | O_NOFOLLOW) and returns
// its path, for a subprocess to fill before it is renamed into place with move_into_place().
std::string create_temporary(const std::string& target);
// Renames `tmp` onto `target` (refusing a device, FIFO or directory there); removes tmp on failure.
void move_into_place(const std::string& tmp, const std::string& target);
// Creates a directory (and parents); InputError if it exists as a file or cannot be made.
void ensure_directory(const std::string& dir);

// Why `name` cannot become a path component (a run or figure name), or nullopt when it can:
// 1..max_name_length characters of [A-Za-z0-9._+-], not starting with '.' or '-'.
std::optional<std::string> unsafe_name_reason(const std::string& name);

// An exclusive, advisory lock on an output directory (DIR/.armctl.lock, flock): a second writer
// gets an InputError while the first holds it. Released when destroyed (or the process ends).
class DirLock {
 public:
  explicit DirLock(const std::string& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// A directory's outputs as one unit: begin_outputs() marks DIR/manifest.json incomplete before the
// first file changes; write_manifest(), last, lists each output file with its size and FNV-1a 64
// hash. verify_manifest() refuses a directory marked incomplete (a run cut short) or whose files
// are not the listed ones (outputs of two runs mixed); one without manifest.json (made by hand)
// passes.
void begin_outputs(const std::string& dir);
void write_manifest(const std::string& dir, const std::vector<std::string>& files);
// InputError naming the file that is missing or differs; `what` names the writer for the hint.
void verify_manifest(const std::string& dir, const std::vector<std::string>& files, const std::string& what);

}  // namespace armctl::io
