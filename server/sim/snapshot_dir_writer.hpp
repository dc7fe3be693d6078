// granlab-sim --snapshots DIR: each frame as DIR/frame_NNNNN.vtp and into DIR/layer.dump, the
// bottom as DIR/bottom.vtp (once in the container frame, where it stays put; a file a frame
// in the lab frame, where it moves with the drive), and DIR/layer.pvd listing them.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/snapshot.hpp"
#include "snapshot/snapshot_files.hpp"

namespace granlab::snapshot {

class SnapshotDirWriter {
 public:
  SnapshotDirWriter(std::filesystem::path dir, double length);
  void add(const SnapshotFrame& f);  // throws std::runtime_error when a file cannot be written
  void finish();                     // the complete layer.pvd
  std::size_t frames() const { return frames_; }

 private:
  void write_collection();
  std::filesystem::path dir_;
  double length_;
  std::ofstream dump_;
  std::size_t frames_ = 0;
  std::vector<PvdEntry> entries_;
};

}  // namespace granlab::snapshot
