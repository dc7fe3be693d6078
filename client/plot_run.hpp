// granlab plot for one run: its E_kin over the run and over one drive cycle (the phase
// τ = t f − cycle: each measured cycle thin, their mean in each phase bin bold).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace granlab::client {

// The gnuplot script; writes its data files into `dir`. `run`: GET /v1/runs/{id};
// `series`: GET /v1/runs/{id}/series?quantity=time,cycle,e_kin.
std::string run_plot_script(const nlohmann::json& run, const nlohmann::json& series,
                            const std::filesystem::path& dir, const std::string& out);

}  // namespace granlab::client
