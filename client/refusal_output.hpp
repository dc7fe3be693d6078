// How every client command reports refused input: each field error as JSON (for scripts) or
// as a line on stderr. Returns the exit status for "input refused".
#pragma once

#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/field_error.hpp"

namespace granlab {

inline int report_refusal(const InvalidInput& e, bool as_json, nlohmann::json head,
                          const std::string& heading) {
  if (as_json) {
    nlohmann::json errs = nlohmann::json::array();
    for (const auto& fe : e.errors())
      errs.push_back({{"path", fe.path}, {"value", fe.value}, {"allowed", fe.allowed}});
    head["errors"] = errs;
    std::cout << head.dump(2) << "\n";
  } else {
    std::cerr << heading << ":\n";
    for (const auto& fe : e.errors()) std::cerr << "  " << fe.message() << "\n";
  }
  return 2;
}

}  // namespace granlab
