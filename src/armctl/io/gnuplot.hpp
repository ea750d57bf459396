#pragma once
// Running gnuplot (Debian package gnuplot-nox) as a subprocess.
#include <string>
#include <vector>

namespace armctl::io {

// The gnuplot executable: $ARMCTL_GNUPLOT if set, else `gnuplot` on PATH. InputError (exit 2)
// saying how to install it when there is none.
std::string find_gnuplot();

// Runs `gnuplot -e DEFINE... SCRIPT` with working directory `workdir` (script is relative to it).
// std::runtime_error with gnuplot's stderr when gnuplot fails. Safe to call from several threads.
void run_gnuplot(const std::string& script, const std::string& workdir,
                 const std::vector<std::string>& defines = {});

// `text` as a single-quoted gnuplot string literal ('' escapes a quote, control characters such as
// a line break become '?'): user text can never end the literal and run as a command.
std::string gnuplot_quote(const std::string& text);
// `text` with control characters replaced by '?', for a comment line.
std::string gnuplot_text(const std::string& text);

}  // namespace armctl::io
