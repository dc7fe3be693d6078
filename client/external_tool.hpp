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

}  // namespace granlab::client
