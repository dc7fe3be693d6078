// `granlab analyze fc|exponent|scaling|hysteresis`: the analysis library on a CSV of measured
// points, offline (no daemon: a lab also feeds it experimental data). Columns are found by
// header name; `--json` prints the shared result schema (common/analysis/analysis_json.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace granlab {

void add_analyze_commands(CLI::App& app, int& exit_code);

}  // namespace granlab
