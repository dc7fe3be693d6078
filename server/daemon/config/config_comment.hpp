// JSON has no comments: in granlabd's config file a key that starts with "//" is one, ignored
// wherever a setting may stand, so the installed file documents every setting in place.
#pragma once

#include <string_view>

namespace granlab::daemon {

inline bool is_config_comment(std::string_view key) {
  return key.starts_with("//");
}

}  // namespace granlab::daemon
