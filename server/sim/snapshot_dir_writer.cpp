#include "snapshot_dir_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace granlab::snapshot {

namespace {
// The collection is rewritten every so many frames (so a killed run leaves one that opens)
// rather than after each: rewriting it a frame would cost O(frames²) bytes.
constexpr std::size_t kCollectionEvery = 64;
}  // namespace

SnapshotDirWriter::SnapshotDirWriter(std::filesystem::path dir, double length)
    : dir_(std::move(dir)), length_(length) {
  std::filesystem::create_directories(dir_);
  dump_.open(dir_ / "layer.dump");
  if (!dump_) throw std::runtime_error("cannot write " + (dir_ / "layer.dump").string());
}

void SnapshotDirWriter::add(const SnapshotFrame& f) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%05zu.vtp", frames_);
  std::ofstream vtp(dir_ / name);
  write_vtp(vtp, f);
  entries_.push_back({f.time, 0, name});
  if (f.lab_frame || frames_ == 0) {
    char bottom_name[40];
    if (f.lab_frame)
      std::snprintf(bottom_name, sizeof bottom_name, "bottom_%05zu.vtp", frames_);
    else
      std::snprintf(bottom_name, sizeof bottom_name, "bottom.vtp");
    std::ofstream bottom(dir_ / bottom_name);
    write_bottom_vtp(bottom, f);
    if (!bottom) throw std::runtime_error("cannot write " + (dir_ / bottom_name).string());
    entries_.push_back({f.time, 1, bottom_name});  // a part a reader holds until the next
  }
  double top = 0;
  for (std::size_t i = 0; i < f.y.size(); ++i) top = std::max(top, f.y[i] + f.radius[i]);
  write_dump(dump_, f, length_, top);
  if (!vtp || !dump_) throw std::runtime_error("cannot write the frames in " + dir_.string());
  if (++frames_ % kCollectionEvery == 1) write_collection();
}

void SnapshotDirWriter::finish() {
  dump_.flush();
  write_collection();
}

void SnapshotDirWriter::write_collection() {
  std::ofstream pvd(dir_ / "layer.pvd");
  write_pvd(pvd, entries_);
  if (!pvd) throw std::runtime_error("cannot write " + (dir_ / "layer.pvd").string());
}

}  // namespace granlab::snapshot
