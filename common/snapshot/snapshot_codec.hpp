// A particle frame as bytes, for a store (the daemon's run_frames table) or a spool file: the
// doubles as their bits in native byte order, the same image on every machine of a cluster.
#pragma once

#include <string>
#include <string_view>

#include "engine/snapshot.hpp"

namespace granlab::snapshot {

std::string encode_frame(const SnapshotFrame& f);
// Throws std::runtime_error for bytes that are not one whole frame.
SnapshotFrame decode_frame(std::string_view bytes);

}  // namespace granlab::snapshot
