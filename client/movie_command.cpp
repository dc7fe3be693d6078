// granlab movie RUN -o layer.mp4: a run's particle frames as a film. Each frame is drawn by
// gnuplot (pngcairo) as discs of the grains' radii coloured by speed, in one gnuplot process
// for all frames, and ffmpeg joins the pictures (H.264, yuv420p: plays everywhere).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>

#include "connection_options.hpp"
#include "daemon_client.hpp"
#include "exit_codes.hpp"
#include "external_tool.hpp"
#include "guarded_command.hpp"
#include "job_commands.hpp"
#include "run_frames_fetch.hpp"
#include "server_reply_output.hpp"
#include "snapshot/snapshot_files.hpp"

namespace granlab::client {

namespace {

namespace fs = std::filesystem;

struct MovieOptions {
  long long run = 0;
  std::string out;
  int fps = 20;
  int width = 1280;
  double speed_max = 0;  // m/s; 0: the fastest grain of the film
  std::vector<double> window;  // {from, to} in mm along the channel; empty: all of it
};

double fastest(const std::vector<SnapshotFrame>& frames) {
  double v = 0;
  for (const auto& f : frames)
    for (std::size_t i = 0; i < f.x.size(); ++i) v = std::max(v, std::hypot(f.vx[i], f.vy[i]));
  return v;
}

// Writes one data file per frame (x, y, r in mm, speed in m/s) and the gnuplot script that
// draws them all into dir/frame_NNNNN.png.
std::string movie_script(const std::vector<SnapshotFrame>& frames, const nlohmann::json& list,
                         const nlohmann::json& run, const MovieOptions& o, const fs::path& dir) {
  const double length = run.at("scene").at("channel").at("length").get<double>() * 1e3;
  const bool lab = run["scene"]["output"]["snapshots"].value("frame", "container") == "lab";
  double xlo = 0, xhi = length, ytop = 0, rmax = 0;
  for (const auto& f : frames)
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      ytop = std::max(ytop, (f.y[i] + f.radius[i]) * 1e3);
      rmax = std::max(rmax, f.radius[i] * 1e3);
      if (lab) {
        xlo = std::min(xlo, (f.x[i] - f.radius[i]) * 1e3);
        xhi = std::max(xhi, (f.x[i] + f.radius[i]) * 1e3);
      }
    }
  if (!o.window.empty()) {
    xlo = o.window[0];
    xhi = o.window[1];
  }
  ytop = std::max(ytop * 1.15, 8 * rmax);  // room above the highest grain of the film
  // The plot area keeps the layer's aspect; the picture adds room for the title and colour key.
  // Even sizes: H.264 in yuv420p takes no odd width or height.
  const int width = o.width / 2 * 2;
  const int height = std::clamp(int(std::lround(width * ytop / (xhi - xlo))) + 140, 240,
                                std::max(240, 2 * width / 3)) /
                     2 * 2;
  const double vmax = o.speed_max > 0 ? o.speed_max : std::max(fastest(frames), 1e-12);
  char head[1024];
  std::snprintf(
      head, sizeof head,
      "set terminal pngcairo size %d,%d font 'sans,11'\n"
      "set size ratio -1\nset xrange [%.9g:%.9g]\nset yrange [-0.2:%.9g]\n"
      "set xlabel 'x (mm, %s frame)'\nset ylabel 'y (mm)'\nset key off\n"
      "set palette defined (0 '#2040c0', 0.5 '#20b060', 1 '#e03020')\n"
      "set cbrange [0:%.9g]\nset cblabel 'speed (m/s)'\n"
      "set object 1 rectangle from %.9g,-0.2 to %.9g,0 fc rgb '#555555' fs solid noborder\n",
      width, height, xlo, xhi, ytop, lab ? "lab" : "container", vmax, xlo, xhi);
  std::string s = head;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu", k);
    std::ofstream data(dir / (std::string(name) + ".dat"));
    data.precision(9);
    for (std::size_t i = 0; i < f.x.size(); ++i)
      data << f.x[i] * 1e3 << " " << f.y[i] * 1e3 << " " << f.radius[i] * 1e3 << " "
           << std::hypot(f.vx[i], f.vy[i]) << "\n";
    const auto& meta = list.at(k);
    char title[256];
    std::snprintf(title, sizeof title,
                  "run %lld: A0 = %.3g cm, f = %.4g Hz    t = %.4f s, cycle %d, phase %.2f", o.run,
                  run["amplitude"].get<double>() * 100, run["frequency"].get<double>(),
                  meta.at("time").get<double>(), meta.at("cycle").get<int>(),
                  meta.at("phase").get<double>());
    s += "set output " + gnuplot_quoted((dir / (std::string(name) + ".png")).string()) + "\n";
    s += "set title " + gnuplot_quoted(title) + "\n";
    s += "plot " + gnuplot_quoted((dir / (std::string(name) + ".dat")).string()) +
         " using 1:2:3:4 with circles fill solid noborder lc palette\n";
  }
  return s;
}

int make_movie(const MovieOptions& o, const ServerAddress& address) {
  DaemonClient client(address);
  int exit_code = kExitOk;
  const auto list = fetch_frame_list(client, o.run, exit_code);
  if (list.is_null()) return exit_code;
  const auto run_reply = client.get("/v1/runs/" + std::to_string(o.run));
  if (!run_reply.ok()) return report_server_refusal(run_reply, "no run to film");
  const auto run = run_reply.json();
  std::vector<SnapshotFrame> frames;
  for (const auto& f : list) {
    std::istringstream text(fetch_frame(client, o.run, f.at("k").get<long long>(), "dump"));
    frames.push_back(snapshot::read_dump(text).at(0));
  }
  const ScratchDir scratch("movie");
  const fs::path& dir = scratch.path();
  std::ofstream(dir / "movie.gp") << movie_script(frames, list, run, o, dir);
  ToolOutcome step = run_tool("gnuplot", "gnuplot " + shell_quoted((dir / "movie.gp").string()),
                              dir, "gnuplot-nox");
  if (step.ok)
    step = run_tool("ffmpeg",
                    "ffmpeg -nostdin -loglevel error -y -framerate " + std::to_string(o.fps) +
                        " -i " + shell_quoted((dir / "frame_%05d.png").string()) +
                        " -c:v libx264 -pix_fmt yuv420p -movflags +faststart " +
                        shell_quoted(fs::absolute(o.out).string()),
                    dir, "ffmpeg");
  if (!step.ok) {
    std::cerr << "granlab: " << step.message;
    return kExitError;
  }
  std::cerr << "wrote " << o.out << ": " << frames.size() << " frames of run " << o.run << ", "
            << double(frames.size()) / double(o.fps) << " s at " << o.fps << " frames/s\n";
  return kExitOk;
}

}  // namespace

void add_movie_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "movie",
      "a run's particle frames as a film: discs coloured by speed (needs gnuplot, ffmpeg)");
  auto server = std::make_shared<ConnectionOptions>();
  auto o = std::make_shared<MovieOptions>();
  cmd->add_option("run", o->run, "run id (its scene needs output.snapshots)")->required();
  cmd->add_option("-o,--output", o->out, "FILE.mp4")->required();
  cmd->add_option("--fps", o->fps, "frames per second of the film (default 20)")
      ->check(CLI::Range(1, 120));
  cmd->add_option("--width", o->width, "picture width in pixels (default 1280)")
      ->check(CLI::Range(320, 3840));
  cmd->add_option("--speed-max", o->speed_max,
                  "speed (m/s) coloured red; default: the fastest grain of the film")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--window", o->window,
                  "FROM TO: the part of the channel shown, in mm (default: all of it)")
      ->expected(2);
  server->add_to(cmd);
  cmd->callback([&exit_code, server, o] {
    exit_code = guarded([&] {
      if (!(o->out.size() > 4 && o->out.substr(o->out.size() - 4) == ".mp4")) {
        std::cerr << "granlab: --output: got \"" << o->out
                  << "\"; allowed: a file name ending in .mp4\n";
        return kExitError;
      }
      if (!o->window.empty() && !(o->window[1] > o->window[0])) {
        std::cerr << "granlab: --window: got " << o->window[0] << " " << o->window[1]
                  << "; allowed: FROM TO in mm with TO above FROM\n";
        return kExitError;
      }
      return make_movie(*o, server->resolve());
    });
  });
}

}  // namespace granlab::client
