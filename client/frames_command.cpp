// granlab frames RUN -o DIR: a run's particle frames (its scene's output.snapshots) from
// granlabd into a directory that ParaView and OVITO open as it is: frame_NNNNN.vtp and a
// layer.pvd collection, and layer.dump (LAMMPS dump custom text, every frame).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "connection_options.hpp"
#include "daemon_client.hpp"
#include "exit_codes.hpp"
#include "job_commands.hpp"
#include "run_frames_fetch.hpp"
#include "server_reply_output.hpp"

namespace granlab::client {

void add_frames_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "frames", "a run's particle frames as ParaView (.vtp, .pvd) and LAMMPS dump (OVITO) files");
  auto server = std::make_shared<ConnectionOptions>();
  auto id = std::make_shared<long long>(0);
  auto out = std::make_shared<std::string>();
  cmd->add_option("run", *id, "run id (see GET /v1/jobs/{id}/runs)")->required();
  cmd->add_option("-o,--output", *out, "directory to write into (made if missing)")->required();
  server->add_to(cmd);
  cmd->callback([&exit_code, server, id, out] {
    try {
      DaemonClient client(server->resolve());
      const auto frames = fetch_frame_list(client, *id, exit_code);
      if (frames.is_null()) return;
      // The bottom: once in the container frame, where it stays; a file a frame in the lab's.
      const auto run = client.get("/v1/runs/" + std::to_string(*id));
      if (!run.ok()) {
        exit_code = report_server_refusal(run, "no run");
        return;
      }
      const bool lab =
          run.json()["scene"]["output"]["snapshots"].value("frame", "container") == "lab";
      const std::filesystem::path dir(*out);
      std::filesystem::create_directories(dir);
      std::ofstream pvd(dir / "layer.pvd"), dump(dir / "layer.dump");
      pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
             "  <Collection>\n";
      for (const auto& f : frames) {
        const long long k = f.at("k").get<long long>();
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05lld.vtp", k);
        std::ofstream vtp(dir / name);
        vtp << fetch_frame(client, *id, k, "vtp");
        dump << fetch_frame(client, *id, k, "dump");
        if (!vtp) throw std::runtime_error("cannot write " + (dir / name).string());
        pvd << "    <DataSet timestep=\"" << f.at("time").dump() << "\" part=\"0\" file=\"" << name
            << "\"/>\n";
        if (lab || k == frames.front().at("k").get<long long>()) {
          char bottom_name[32];
          std::snprintf(bottom_name, sizeof bottom_name, lab ? "bottom_%05lld.vtp" : "bottom.vtp",
                        k);
          std::ofstream bottom(dir / bottom_name);
          bottom << fetch_frame(client, *id, k, "bottom_vtp");
          if (!bottom) throw std::runtime_error("cannot write " + (dir / bottom_name).string());
          pvd << "    <DataSet timestep=\"" << f.at("time").dump() << "\" part=\"1\" file=\""
              << bottom_name << "\"/>\n";
        }
      }
      pvd << "  </Collection>\n</VTKFile>\n";
      if (!pvd || !dump) throw std::runtime_error("cannot write into " + dir.string());
      std::cout << frames.size() << " frames of run " << *id << " in " << dir.string()
                << " (layer.pvd for ParaView, layer.dump for OVITO)\n";
      exit_code = kExitOk;
    } catch (const ServerRefused& e) {  // a frame refused partway, e.g. the token revoked
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = e.status() == 401 || e.status() == 403 ? kExitAuth : kExitError;
    } catch (const std::exception& e) {
      std::cerr << "granlab: " << e.what() << "\n";
      exit_code = kExitError;
    }
  });
}

}  // namespace granlab::client
