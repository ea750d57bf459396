#pragma once
// Small helpers shared by test files: read a file, run a shell command, scratch directories.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace armctl::test {

// The first index where two vectors differ in any bit (-0 against 0, another NaN), -1 when they
// are the same bits; their size when only the sizes differ.
template <class A, class B>
long first_bit_difference(const A& a, const B& b) {
  const long n = std::min<long>(a.size(), b.size());
  for (long i = 0; i < n; ++i)
    if (std::memcmp(&a(i), &b(i), sizeof(double)) != 0) return i;
  return a.size() == b.size() ? -1 : n;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Exit code of `cmd` run by /bin/sh, -1 if it did not exit normally.
inline int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs the armctl binary under test with `args` (stderr merged into the output).
struct CliResult {
  int code;  // exit code, -1 if it did not exit normally
  std::string output;
};
inline CliResult run_armctl(const std::string& args) {
  const std::string cmd = std::string(ARMCTL_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A scratch directory name under /tmp, unique per process (several build trees may run their
// tests at once), removed when the test program exits.
inline std::filesystem::path scratch_dir(const std::string& name) {
  static struct Cleanup {
    std::vector<std::filesystem::path> dirs;
    ~Cleanup() {
      std::error_code ec;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
  } cleanup;
  cleanup.dirs.push_back(std::filesystem::temp_directory_path() /
                         ("armctl-" + name + "-" + std::to_string(::getpid())));
  return cleanup.dirs.back();
}

}  // namespace armctl::test
