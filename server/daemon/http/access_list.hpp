// Who may do what: named tokens with a role, from the token file (docs/security.md). Each line
// of a multi-user file is `NAME ROLE sha256:HEX`, the SHA-256 of the token, so the file holds
// no token that could be copied from it (`granlabd --add-token NAME ROLE` makes one and
// prints it once); a file whose first line is a bare token is the single-token configuration,
// one admin. Tokens are compared by their hashes, in time independent of where they differ;
// no token or hash is ever logged or echoed. The file is read again when it changes (its
// modification time or size, looked at most once a second): adding or revoking a user needs
// no restart, and a changed file that is wrong keeps the list in force and is logged.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/enum_names.hpp"

namespace granlab::daemon {

// read: every GET. submit: also jobs of its own (submit, cancel its own). admin: everything
// (cancel anyone's, backup, prune).
enum class Role { read, submit, admin };

struct Caller {
  std::string name;
  Role role = Role::read;
  bool may(Role needed) const { return int(role) >= int(needed); }
};

struct NamedToken {
  std::string name;
  Role role = Role::read;
  std::string sha256;  // hex of the token's SHA-256
};

// The lines of a token file; std::runtime_error naming the line and what is wrong (never a
// token). A bare token on the first line is {"admin", admin, its hash}.
std::vector<NamedToken> parse_token_list(const std::string& text, const std::string& path);
// A line for a new user and its token (32 random bytes, base64url): {line, token}.
std::pair<std::string, std::string> new_token_line(const std::string& name, Role role);

class AccessList {
 public:
  AccessList();                                          // no token: everyone is "local", admin
  static AccessList single(const std::string& token);    // one admin, for tests and embedders
  static AccessList from_file(const std::string& path);  // throws as parse_token_list

  bool open() const;  // no token configured
  // The caller holding this bearer token, if any.
  std::optional<Caller> find(const std::string& token) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;  // shared by copies: one file, one reload
};

}  // namespace granlab::daemon

namespace granlab {
template <>
struct EnumNames<daemon::Role> {
  static constexpr std::array table{std::pair{daemon::Role::read, "read"},
                                    std::pair{daemon::Role::submit, "submit"},
                                    std::pair{daemon::Role::admin, "admin"}};
};
}  // namespace granlab

namespace granlab::daemon {
inline const char* to_string(Role r) {
  return granlab::to_string<Role>(r);
}
}  // namespace granlab::daemon
