// `granlab scene ...`: check a scene offline, without a daemon — the same validation the
// engine and the daemon apply, the canonical form, its hash and what the engine derives.
#pragma once

#include <CLI/CLI.hpp>

namespace granlab {

void add_scene_commands(CLI::App& app, int& exit_code);
void add_presets_command(CLI::App& app);  // presets_command.cpp

}  // namespace granlab
