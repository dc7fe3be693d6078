// The commands that talk to granlabd: submit, fc, jobs, show, watch, wait, cancel, result,
// series, server status; and reproduce (a paper's study). Every one takes --json (the API's own
// JSON) and --server.
#pragma once

#include <CLI/CLI.hpp>

namespace granlab::client {

void add_job_commands(CLI::App& app, int& exit_code);
void add_result_commands(CLI::App& app, int& exit_code);
void add_server_commands(CLI::App& app, int& exit_code);  // server_commands.cpp
void add_plot_command(CLI::App& app, int& exit_code);
void add_reproduce_command(CLI::App& app, int& exit_code);
void add_frames_command(CLI::App& app, int& exit_code);  // frames_command.cpp
void add_movie_command(CLI::App& app, int& exit_code);   // movie_command.cpp

}  // namespace granlab::client
