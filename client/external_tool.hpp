// The Debian programs the client draws with (gnuplot for plots and movie frames, ffmpeg for
// movies), run as child processes with their stderr kept for the message when they fail.
#pragma once

#include <filesystem>
#include <string>

namespace granlab::client {

struct ToolOutcome {
  bool ok = false;
  std::string message;  // when not ok: "gnuplot failed (exit 1)\n<its stderr>", or not installed
};

// Runs `command` (a shell line whose program is `program`) with stderr into `scratch_dir`.
// `package`: the Debian package that provides it, named when the program is missing.
ToolOutcome run_tool(const std::string& program, const std::string& command,
                     const std::filesystem::path& scratch_dir, const std::string& package);

// `s` in single quotes for the shell (a quote inside closes, escapes and reopens).
std::string shell_quoted(const std::string& s);
// `s` in single quotes for a gnuplot script (a quote inside doubled): file names and titles
// the user chose must not end the string and become gnuplot commands.
std::string gnuplot_quoted(const std::string& s);

// A private scratch directory ($TMPDIR/granlab_<what>_XXXXXX by mkdtemp: new, mode 0700, so
// no other user can put files in it), removed with everything in it when this goes away.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& what);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace granlab::client
