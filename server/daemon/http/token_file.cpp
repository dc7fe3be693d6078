#include "http/token_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace granlab::daemon {

std::string read_private_file(const std::string& path) {
  const std::string name = "token_file " + path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw std::runtime_error(name + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(name + " is not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
    throw std::runtime_error(name + " is readable or writable by group or others (mode " + mode +
                             "): a token others can read protects nothing; chmod 600 " + path);
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error(name + ": cannot be read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string read_token_file(const std::string& path) {
  const std::string name = "token_file " + path;
  std::istringstream in(read_private_file(path));
  std::string token;
  std::getline(in, token);
  while (!token.empty() && (token.back() == ' ' || token.back() == '\r' || token.back() == '\t'))
    token.pop_back();
  if (token.empty()) throw std::runtime_error(name + " is empty (the token is its first line)");
  return token;
}

}  // namespace granlab::daemon
