// granlab: the command-line client. Exit codes: `granlab help exit-codes` (client/exit_codes.hpp
// for the commands that talk to granlabd; analyze and scene: 2 refused, 4 not determinable).
#include <iostream>

#include <CLI/CLI.hpp>

#include "analyze_commands.hpp"
#include "engine/engine_version.hpp"
#include "job_commands.hpp"
#include "scene_commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"granlab: simulate and analyse the horizontally shaken granular layer"};
  app.require_subcommand(1);
  int exit_code = 0;
  auto* version = app.add_subcommand("version", "print the client and engine versions");
  version->callback([] {
    std::cout << "granlab " << GRANLAB_VERSION << " (engine " << granlab::kEngineVersion << ")\n";
  });
  granlab::add_scene_commands(app, exit_code);
  granlab::add_presets_command(app);
  granlab::add_analyze_commands(app, exit_code);
  granlab::client::add_job_commands(app, exit_code);
  granlab::client::add_result_commands(app, exit_code);
  granlab::client::add_plot_command(app, exit_code);
  granlab::client::add_reproduce_command(app, exit_code);
  granlab::client::add_frames_command(app, exit_code);
  granlab::client::add_movie_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 1;
  }
  return exit_code;
}
