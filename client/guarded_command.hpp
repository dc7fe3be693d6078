// Every client command that talks to granlabd ends the same way on a failure: one line on
// stderr (each refused field on its own) and the exit code of `granlab help exit-codes`.
#pragma once

#include <iostream>

#include "daemon_client.hpp"
#include "exit_codes.hpp"
#include "scene/field_error.hpp"

namespace granlab::client {

// fn() returns the command's exit code; a failure it throws becomes the line and the code.
template <typename Fn>
int guarded(Fn&& fn) {
  try {
    return fn();
  } catch (const InvalidInput& e) {
    std::cerr << "granlab: refused:\n";
    for (const auto& fe : e.errors()) std::cerr << "  " << fe.message() << "\n";
    return kExitError;
  } catch (const ServerRefused& e) {
    std::cerr << "granlab: " << e.what() << "\n";
    return e.status() == 401 || e.status() == 403 ? kExitAuth : kExitError;
  } catch (const std::exception& e) {  // DaemonUnreachable, I/O, ...
    std::cerr << "granlab: " << e.what() << "\n";
    return kExitError;
  }
}

}  // namespace granlab::client
