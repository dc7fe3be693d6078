#include "external_tool.hpp"

#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace granlab::client {

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string gnuplot_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

ScratchDir::ScratchDir(const std::string& what) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("granlab_" + what + "_XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr)
    throw std::runtime_error("cannot make a scratch directory " + pattern + ": " +
                             std::strerror(errno));
  path_ = buf.data();
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;  // a destructor must not throw; what cannot be removed stays
  std::filesystem::remove_all(path_, ignored);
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
