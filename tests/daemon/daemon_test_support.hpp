// A temporary database file per test, and the small scenes daemon tests run (under a second).
#pragma once

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "pool/run_pool.hpp"
#include "store/job_types.hpp"

namespace granlab::daemon::test {

// A planned run at 3 cm and `f` for store tests: its scene text and hash as given.
inline NewRun planned_run(double f, const std::string& hash_prefix = "hash-",
                          const std::string& scene = "{}", double planned_steps = 1000) {
  NewRun n;
  n.amplitude = 0.03;
  n.frequency = f;
  n.scene = scene;
  n.scene_hash = hash_prefix + std::to_string(f);
  n.planned_steps = planned_steps;
  return n;
}

class TempDatabase {
 public:
  TempDatabase() {
    static std::atomic<int> n{0};
    dir_ = std::filesystem::temp_directory_path() /
           ("granlabd_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::create_directories(dir_);
  }
  ~TempDatabase() { std::filesystem::remove_all(dir_); }
  std::string path() const { return (dir_ / "granlab.db").string(); }

 private:
  std::filesystem::path dir_;
};

// 60 grains, soft springs, one measured cycle: the whole engine path in ~0.3 s.
inline nlohmann::json small_scene(double frequency = 2.0) {
  return {{"preset", "ristow1997"},
          {"grains", {{"count", 60}}},
          {"channel", {{"length", 0.02016}}},
          {"contact", {{"kn", 1e4}}},
          {"integrator", {{"kind", "verlet"}}},
          {"drive", {{"amplitude", 0.03}, {"frequency", frequency}}},
          {"run", {{"transient_cycles", 0}, {"measured_cycles", 1}}}};
}

// Polls until pred() holds or the timeout passes; returns pred()'s last value.
template <typename Pred>
bool eventually(Pred pred, double seconds = 30) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace granlab::daemon::test
