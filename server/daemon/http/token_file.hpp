// The server's bearer token, read from its file. The file must be the admin's alone: a token
// that the group or others can read is no secret, so such a file is refused, not warned about.
#pragma once

#include <string>

namespace granlab::daemon {

// The file's text, after the checks below (a file of the admin's alone). Throws
// std::runtime_error naming the file and the reason, never its content.
std::string read_private_file(const std::string& path);

// The token: the file's first line without trailing spaces or CR. Throws
// std::runtime_error naming the file and the reason (missing, not a regular file, readable
// by group or others with its mode, empty). The token itself never appears in the message.
std::string read_token_file(const std::string& path);

}  // namespace granlab::daemon
