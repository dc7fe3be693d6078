// Instants as the store records them: the ISO 8601 text the API and the log show
// ("2026-12-14T19:02:03.123Z") and milliseconds since the epoch, what is compared and
// subtracted. Both are made once, when the instant is recorded: nothing re-parses a time on
// read. parse_utc_ms is the one parser, for rows written before the milliseconds were kept.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace granlab::daemon {

struct UtcInstant {
  std::int64_t ms = 0;  // since 1970-01-01T00:00:00Z
  std::string text;     // ISO 8601, UTC, milliseconds
};

UtcInstant utc_instant_now();
std::string utc_now();  // utc_instant_now().text
// "YYYY-MM-DDTHH:MM:SS[.mmm]Z" to milliseconds since the epoch; none for any other text.
std::optional<std::int64_t> parse_utc_ms(std::string_view iso);

}  // namespace granlab::daemon
