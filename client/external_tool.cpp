#include "external_tool.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

namespace granlab::client {

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

ToolOutcome run_tool(const std::string& program, const std::string& command,
                     const std::filesystem::path& scratch_dir, const std::string& package) {
  const auto err_file = scratch_dir / (program + ".err");
  const int rc = std::system((command + " 2>" + shell_quoted(err_file.string())).c_str());
  if (rc == 0) return {true, ""};
  std::ifstream in(err_file);
  std::string err(std::istreambuf_iterator<char>(in), {});
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::string message = program + " failed (exit " + std::to_string(code) + ")";
  if (code == 127)
    message +=
        ": " + program + " is not installed (deploy/install-deps.sh installs " + package + ")";
  return {false, message + "\n" + err};
}

}  // namespace granlab::client
