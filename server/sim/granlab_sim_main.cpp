// granlab-sim: runs one scene with the engine and prints a JSON summary on stdout.
// Exit status: 0 completed, 1 usage or I/O error, 2 scene refused, 3 stopped by a watchdog,
// 4 cancelled (SIGINT/SIGTERM).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <CLI/CLI.hpp>

#include "engine/engine_json.hpp"
#include "engine/engine_run.hpp"
#include "engine/engine_version.hpp"
#include "engine/resolved_scene.hpp"
#include "engine/scene_hash.hpp"
#include "engine/simd_path.hpp"
#include "scene/field_error.hpp"
#include "scene/scene_canonical.hpp"
#include "scene/scene_json.hpp"
#include "sim/csv_series_sink.hpp"
#include "sim/grain_state_csv.hpp"
#include "sim/snapshot_dir_writer.hpp"
#include "sim/spool_worker.hpp"

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) { g_cancel.store(true); }

std::string read_all(const std::string& path) {
  if (path == "-") return {std::istreambuf_iterator<char>(std::cin), {}};
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace granlab;
  CLI::App app{"granlab-sim: run one granlab scene (JSON, SI units) and print a JSON summary"};
  std::string scene_path, series_path, state_path, settled_path, final_path, spool_dir,
      snapshot_dir;
  std::int64_t steps = -1;
  double checkpoint_seconds = 60;
  bool no_settle = false, progress = false, canonical_only = false;
  app.add_option("scene", scene_path, "scene file, or - for standard input");
  app.add_option("--spool", spool_dir,
                 "run the run spooled in DIR by granlabd's Slurm executor (scene.json in; "
                 "samples, checkpoint and result.json out)");
  app.add_option("--checkpoint-seconds", checkpoint_seconds,
                 "with --spool: wall seconds between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--series", series_path, "write the samples to this CSV file");
  app.add_option("--steps", steps, "run exactly N steps of the driven phase")->check(CLI::PositiveNumber);
  app.add_option("--initial-state", state_path,
                 "start from these grains (CSV: x,y,radius[,vx,vy,w]) instead of the packing");
  app.add_flag("--no-settle", no_settle, "with --initial-state: start the drive at once");
  app.add_option("--save-settled", settled_path,
                 "write the settled layer (CSV, as --initial-state reads it) before the drive");
  app.add_option("--save-final", final_path,
                 "write the grains at the end of the drive, in the lab frame (CSV, as "
                 "--initial-state reads it; a drive ending on a whole cycle continues from it)");
  app.add_option("--snapshots", snapshot_dir,
                 "write the frames the scene's output.snapshots asks for into DIR: ParaView "
                 "(frame_NNNNN.vtp, bottom.vtp, layer.pvd) and LAMMPS dump text (layer.dump)");
  app.add_flag("--progress", progress, "progress lines on stderr");
  app.add_flag("--canonical", canonical_only, "print the canonical scene and its hash, run nothing");
  bool version = false;
  app.add_flag("--version", version,
               "print the engine version and the kernels' instruction set this CPU runs "
               "(GRANLAB_SIMD=scalar|avx2|avx512 chooses another)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 1;
  }
  try {
    // Decided once, before anything runs: a GRANLAB_SIMD this CPU cannot run is an error here.
    const std::string kernels = simd_path_report();
    if (version) {
      std::cout << "granlab-sim (engine " << kEngineVersion << "), kernels " << kernels << "\n";
      return 0;
    }
    if (!spool_dir.empty())  // the Slurm job's log names the node's choice
      std::cerr << "granlab-sim: kernels " << kernels << "\n";
  } catch (const std::exception& e) {
    std::cerr << "granlab-sim: " << e.what() << "\n";
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!spool_dir.empty()) return run_spool_worker(spool_dir, checkpoint_seconds, g_cancel);
  if (scene_path.empty()) {
    std::cerr << "granlab-sim: a scene file (or - for standard input) is required\n";
    return 1;
  }

  ResolvedScene resolved;
  try {
    resolved = resolve_scene_text(read_all(scene_path));
  } catch (const InvalidInput& e) {
    std::cerr << "granlab-sim: scene refused:\n";
    for (const auto& fe : e.errors()) std::cerr << "  " << fe.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "granlab-sim: " << e.what() << "\n";
    return 1;
  }
  const Scene& scene = resolved.scene;
  if (canonical_only) {
    std::cout << nlohmann::json{{"scene", nlohmann::json::parse(canonical_text(scene))},
                                {"scene_hash", scene_hash(scene)},
                                {"engine_version", kEngineVersion}}
                     .dump(2)
              << "\n";
    return 0;
  }

  RunControl control;
  control.cancel = &g_cancel;
  if (steps > 0) control.drive_steps = steps;
  try {
    if (!state_path.empty()) {
      control.initial_state = read_grain_state_csv(state_path);
      control.settle_initial_state = !no_settle;
      if (int(control.initial_state->size()) != scene.grains.count)
        throw InvalidInput({{"grains.count", std::to_string(scene.grains.count),
                             "the number of grains in " + state_path + ": " +
                                 std::to_string(control.initial_state->size())}});
    }
    if (progress) {
      control.on_progress = [](const Progress& p) {
        // At most one line every two seconds: readable in a terminal and in a log.
        static auto last = std::chrono::steady_clock::time_point{};
        const auto now = std::chrono::steady_clock::now();
        const double pct = 100.0 * double(p.steps_done) / p.steps_planned;
        if (now - last < std::chrono::seconds(2) && pct < 100.0) return;
        last = now;
        std::fprintf(stderr, "%s: %lld / %.0f steps (%.0f%%)\n", p.phase,
                     static_cast<long long>(p.steps_done), p.steps_planned, pct);
      };
    }
    if (!settled_path.empty()) {
      const double length = scene.channel.length;
      control.on_settled = [settled_path, length](const GrainState& st) {
        write_grain_state_csv(settled_path, st, length);
      };
    }
    if (!final_path.empty()) {
      const double length = scene.channel.length;
      control.on_finished = [final_path, length](const GrainState& st) {
        write_grain_state_csv(final_path, st, length);
      };
    }
    std::unique_ptr<snapshot::SnapshotDirWriter> frames;
    if (!snapshot_dir.empty()) {
      if (!scene.output.snapshots)
        throw InvalidInput({{"output.snapshots", "missing",
                             "an object, e.g. {\"every_cycles\": 1, \"phases\": [0, 0.5]}, "
                             "for --snapshots to write anything"}});
      frames = std::make_unique<snapshot::SnapshotDirWriter>(snapshot_dir, scene.channel.length);
      control.on_snapshot = [&frames](const SnapshotFrame& f) { frames->add(f); };
    }
    std::unique_ptr<CsvSeriesSink> csv;
    NullSampleSink null_sink;
    if (!series_path.empty()) csv = std::make_unique<CsvSeriesSink>(series_path);
    SampleSink& sink = csv ? static_cast<SampleSink&>(*csv) : null_sink;

    const RunResult result = run_scene(resolved, sink, control);
    if (csv) csv->close();
    nlohmann::json summary = to_json(result);
    summary["scene_hash"] = scene_hash(scene);
    if (frames) {
      frames->finish();
      summary["snapshots"] = frames->frames();
    }
    summary["scene"] = nlohmann::json::parse(canonical_text(scene));
    std::cout << summary.dump(2) << "\n";
    if (result.status == RunStatus::watchdog) {
      std::cerr << "granlab-sim: stopped by watchdog: " << result.watchdog->message << "\n";
      return 3;
    }
    if (result.status == RunStatus::cancelled) {
      std::cerr << "granlab-sim: cancelled\n";
      return 4;
    }
    return 0;
  } catch (const InvalidInput& e) {
    std::cerr << "granlab-sim: refused:\n";
    for (const auto& fe : e.errors()) std::cerr << "  " << fe.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "granlab-sim: " << e.what() << "\n";
    return 1;
  }
}
