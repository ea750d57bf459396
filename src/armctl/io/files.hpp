#pragma once
// Output files are written to a temporary name in the same directory and renamed into place,
// so a reader never sees a half-written file under its final name.
#include <functional>
#include <ostream>
#include <string>

namespace armctl::io {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);
// Creates a directory (and parents); InputError if it exists as a file or cannot be made.
void ensure_directory(const std::string& dir);

}  // namespace armctl::io
