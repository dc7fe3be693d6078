// --server and --token-file, which every command that talks to granlabd takes.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "daemon_client.hpp"

namespace granlab::client {

struct ConnectionOptions {
  std::string server, token_file;
  void add_to(CLI::App* cmd) {
    cmd->add_option("--server", server,
                    "granlabd address (default: GRANLAB_SERVER, ~/.config/granlab/config.json, "
                    "http://127.0.0.1:8765)");
    cmd->add_option("--token-file", token_file,
                    "file holding the server's token (default: GRANLAB_TOKEN_FILE, GRANLAB_TOKEN, "
                    "token_file in the config file)");
  }
  ServerAddress resolve() const { return resolve_server(server, token_file); }
};

}  // namespace granlab::client
