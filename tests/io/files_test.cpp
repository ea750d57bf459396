// Output files and run directories (io/files.hpp, io/run_dir.hpp). Each test names the defect.
#include <csignal>
#include <filesystem>
#include <fstream>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/json.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::InputError;
using armctl::test::slurp;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path d = armctl::test::scratch_dir("files-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void write_text(const fs::path& p, const std::string& text) {
  armctl::io::write_file_atomically(p.string(), [&](std::ostream& o) { o << text; });
}
}  // namespace

TEST(Files, PlantedLinkAtTheOldTemporaryNameIsNotFollowed) {
  // bug: the temporary name was .tmp-<pid>-<file>, opened through symlinks: a planted link got
  // another file overwritten.
  const auto d = fresh("link");
  const fs::path victim = d / "victim.txt";
  std::ofstream(victim) << "precious";
  fs::create_symlink(victim, d / (".tmp-" + std::to_string(::getpid()) + "-out.txt"));
  write_text(d / "out.txt", "new");
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_EQ(slurp(d / "out.txt"), "new");
}

TEST(Files,
     FifoAndDirectoryNotReplaced) {  // bug: --json onto a device node replaced it with a file
  const auto d = fresh("fifo");
  const fs::path fifo = d / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(write_text(fifo, "x"), InputError);
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::create_directories(d / "sub");
  EXPECT_THROW(write_text(d / "sub", "x"), InputError);
  EXPECT_TRUE(fs::is_directory(d / "sub"));
  for (const auto& e : fs::directory_iterator(d))  // no temporary left behind
    EXPECT_NE(e.path().filename().string().rfind(".tmp-", 0), 0u) << e.path();
}

TEST(Files, FailedWriteKeepsTheOldFileAndNoTemporary) {  // bug: a full disk left a truncated file
  const auto d = fresh("full");
  write_text(d / "out.txt", "old");
  // A file-size limit makes write(2) fail with EFBIG as a full disk fails with ENOSPC.
  struct rlimit old {};
  ::getrlimit(RLIMIT_FSIZE, &old);
  auto previous = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1 << 16;
  ::setrlimit(RLIMIT_FSIZE, &small);
  EXPECT_THROW(write_text(d / "out.txt", std::string(1 << 20, 'x')), InputError);
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(slurp(d / "out.txt"), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Files, SecondWriterRefused) {  // bug: two concurrent runs into one directory mixed their files
  const auto d = fresh("lock");
  armctl::io::DirLock first(d.string());
  EXPECT_THROW(armctl::io::DirLock second(d.string()), InputError);
}

TEST(Files, RunDirectoryIsOneUnit) {
  // bug: after a kill between the two renames (or two writers), log.csv and summary.json came
  // from different runs and plot read them together.
  const auto d = fresh("unit");
  const auto sc =
      armctl::fixture::build_with(armctl::fixture::paper_doc(), {"simulation.duration=0.05"});
  const auto run = armctl::app::run_scenario(sc);
  armctl::io::write_run_dir(d.string(), sc, run);
  EXPECT_NO_THROW(armctl::io::load_run_dir(d.string()));
  const std::string log = slurp(d / "log.csv");
  // Another run's log under the same name: refused, naming log.csv.
  write_text(d / "log.csv", log.substr(0, log.size() / 2));
  try {
    armctl::io::load_run_dir(d.string());
    FAIL() << "mixed run directory accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("log.csv"), std::string::npos) << e.what();
  }
  // A writer cut short after marking the directory: refused, naming manifest.json.
  write_text(d / "log.csv", log);
  armctl::io::begin_outputs(d.string());
  try {
    armctl::io::load_run_dir(d.string());
    FAIL() << "incomplete run directory accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
  }
}

// The manifest's format: version 2 records XXH64; a version-1 directory (an older armctl: no
// "version", FNV-1a 64 hashes) still verifies, and a version this build does not know is refused.
// Bugs caught: old run directories becoming unreadable after the hash change, a manifest whose
// recorded hash is not XXH64 of the file, and a future format silently checked as this one.
TEST(Files, ManifestVersionsAndTheirHashes) {
  const auto d = fresh("manifest-versions");
  write_text(d / "a.txt", "abc");
  armctl::io::write_manifest(d.string(), {"a.txt"});
  const auto m = armctl::Json::parse(slurp(d / "manifest.json"));
  EXPECT_EQ(m["version"], 2);
  EXPECT_EQ(m["files"]["a.txt"]["xxh64"], "44bc2cf5ad770999");  // the reference XXH64 of "abc"
  EXPECT_NO_THROW(armctl::io::verify_manifest(d.string(), {"a.txt"}, "test"));
  // FNV-1a 64 of "abc" as version-1 writers took it (prime 0x100000001b3, offset basis
  // 1469598103934665603, the standard basis one digit short; computed apart, in Python).
  write_text(
      d / "manifest.json",
      R"({"complete": true, "files": {"a.txt": {"bytes": 3, "fnv1a64": "e16801510db89efd"}}})");
  EXPECT_NO_THROW(armctl::io::verify_manifest(d.string(), {"a.txt"}, "test"));
  write_text(d / "a.txt", "abd");
  EXPECT_THROW(armctl::io::verify_manifest(d.string(), {"a.txt"}, "test"), InputError);
  write_text(d / "a.txt", "abc");
  write_text(d / "manifest.json",
             R"({"complete": true, "version": 3, "files": {"a.txt": {"bytes": 3, "xxh64": "0"}}})");
  EXPECT_THROW(armctl::io::verify_manifest(d.string(), {"a.txt"}, "test"), InputError);
}
