// How a client command reports what the server refused: the server's own words (title,
// detail, every field with its path, value and what is allowed), on stderr.
#pragma once

#include <iostream>
#include <string>

#include "daemon_client.hpp"
#include "exit_codes.hpp"

namespace granlab::client {

inline int report_server_refusal(const ApiReply& r, const std::string& what) {
  std::cerr << "granlab: " << what << ": HTTP " << r.status;
  try {
    const auto p = r.json();
    std::cerr << " " << p.value("title", "") << "\n";
    if (p.contains("errors") && !p["errors"].empty()) {
      for (const auto& e : p["errors"])
        std::cerr << "  " << e["message"].get<std::string>() << "\n";
    } else {
      std::cerr << "  " << p.value("detail", r.body) << "\n";
    }
  } catch (const std::exception&) {
    std::cerr << "\n  " << r.body << "\n";
  }
  return r.status == 401 || r.status == 403 ? kExitAuth : kExitError;
}

}  // namespace granlab::client
