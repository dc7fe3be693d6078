// `granlab reproduce ristow1997`: the paper's study through granlabd (study_plan.hpp), followed
// to its end, then its numbers (results.json) and the report (REPRODUCTION.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "connection_options.hpp"
#include "exit_codes.hpp"
#include "guarded_command.hpp"
#include "job_commands.hpp"
#include "quantity_text.hpp"
#include "scene/accuracy_presets.hpp"
#include "scene/field_error.hpp"
#include "set_assignment.hpp"
#include "study_driver.hpp"
#include "study_figures.hpp"
#include "study_report.hpp"
#include "study_results.hpp"

namespace granlab::client {

namespace {

struct ReproduceOptions {
  ConnectionOptions connection;
  std::string study, accuracy = "standard", state, report, amplitudes, timeout, beside;
  std::vector<std::string> sets;
  bool no_wait = false, no_sensitivity = false, no_causes = false, json = false;
  int hysteresis_seeds = 3, hysteresis_wait = 64;
};

void write_file(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

// Another preset's results of the same study (its results.json), for the report's second column.
nlohmann::json read_beside(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InvalidInput({{"--beside", "\"" + path + "\"", "a readable results.json of the study"}});
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput({{"--beside", "\"" + path + "\"", std::string("valid JSON: ") + e.what()}});
  }
  if (!j.is_object() || !j.contains("preset") || !j["preset"].is_string() ||
      !j.contains("accuracy") || !j.contains("amplitudes"))
    throw InvalidInput({{"--beside", "\"" + path + "\"",
                         "the results.json of a study (with preset, accuracy and amplitudes)"}});
  return j;
}

int reproduce(const ReproduceOptions& o, const std::string& command) {
  StudyOptions so;
  so.accuracy = o.accuracy;
  for (const auto& s : o.sets) so.sets.push_back(parse_assignment(s));
  if (!o.amplitudes.empty()) so.amplitudes = parse_lengths(o.amplitudes, "--amplitudes");
  so.sensitivity = !o.no_sensitivity;
  so.causes = !o.no_causes;
  if (o.hysteresis_seeds < 0 || o.hysteresis_seeds > 10)
    throw InvalidInput({{"--hysteresis-seeds", std::to_string(o.hysteresis_seeds),
                         "0 (no slow chains) to 10 packings"}});
  if (o.hysteresis_wait < 8 || o.hysteresis_wait > 1000)
    throw InvalidInput({{"--hysteresis-wait", std::to_string(o.hysteresis_wait),
                         "8 to 1000 cycles after each step in f"}});
  so.hysteresis_seeds = o.hysteresis_seeds;
  so.hysteresis_wait_cycles = o.hysteresis_wait;
  StudyPlan plan = study_plan(o.study, so);
  nlohmann::json beside;  // read first: a bad file is refused before the study is followed
  if (!o.beside.empty()) beside = read_beside(o.beside);
  std::cerr << "study " << plan.name << ": " << plan.items.size() << " jobs, accuracy preset "
            << accuracy_summary_line(accuracy_preset(o.accuracy)) << "\n";
  DaemonClient client(o.connection.resolve());
  const std::string state = o.state.empty() ? default_study_state(plan) : o.state;
  StudyDriver driver(client, plan, state);
  const double limit = o.timeout.empty() ? 0 : parse_duration(o.timeout, "--timeout");
  const StudyStatus status = driver.run(!o.no_wait, display_for_stderr(), limit);
  std::cerr << "study state: " << state << "\n";
  if (!status.finished()) {
    if (o.no_wait) return kExitOk;
    std::cerr << "granlab: the study is still running after " << o.timeout
              << "; run the same command again to follow it\n";
    return kExitTimeout;
  }
  nlohmann::json results = study_results(driver.plan(), status);
  if (!o.report.empty()) {
    const std::filesystem::path dir(o.report);
    // Another engine's f_c on the same scene (bench/lammps_fc.py --json), shown beside ours.
    const std::filesystem::path other = dir / "reproduction" / "independent_engine.json";
    if (std::filesystem::exists(other)) {
      try {
        results["independent_engine"] = nlohmann::json::parse(std::ifstream(other));
      } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(other.string() + " is not valid JSON (" + e.what() +
                                 "): write it again with bench/lammps_fc.py --json, or remove it");
      }
    }
    write_file(dir / "reproduction" / "results.json", results.dump(2) + "\n");
    const auto figures = write_study_figures(status, results, dir / "reproduction", beside);
    write_file(dir / "REPRODUCTION.md", study_report_markdown(results, command, figures, beside));
    std::cerr << "wrote " << (dir / "REPRODUCTION.md").string() << " and "
              << (dir / "reproduction" / "results.json").string() << "\n";
  }
  if (o.json)
    std::cout << results.dump(2) << "\n";
  else
    std::cout << study_report_markdown(results, command, {}, beside);
  int failed = 0;
  for (const auto& [key, job] : status.jobs)
    if (job.state == "failed") ++failed;
  if (failed)
    std::cerr << "granlab: " << failed << " of the study's jobs failed (see the report)\n";
  return failed ? kExitJobFailed : kExitOk;
}

}  // namespace

void add_reproduce_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "reproduce", "run a paper's whole study through granlabd and report it beside the paper");
  auto o = std::make_shared<ReproduceOptions>();
  o->connection.add_to(cmd);
  cmd->add_option("study", o->study, "the study: ristow1997")->required();
  cmd->add_option("--accuracy", o->accuracy,
                  "accuracy preset of every run: quick, standard (default), stiff or paper");
  cmd->add_option("--set", o->sets, "override a field of every scene: KEY=VALUE");
  cmd->add_option("--amplitudes", o->amplitudes,
                  "only these amplitudes, e.g. 1cm,3cm,7cm (default: the paper's 13)");
  cmd->add_flag("--no-sensitivity", o->no_sensitivity,
                "skip the work at 3 cm beyond its f_c search: sensitivity, causes, high ε, hysteresis");
  cmd->add_flag("--no-causes", o->no_causes,
                "skip the candidate-cause searches at 3 cm (γ_n, cycles, Gear, bottom row, "
                "tangential spring, seeds)");
  cmd->add_option("--hysteresis-seeds", o->hysteresis_seeds,
                  "packings of the slow up/down chains at 3 cm (default 3; 0: none)");
  cmd->add_option("--hysteresis-wait", o->hysteresis_wait,
                  "cycles each step of the slow chains waits before its last window (default 64)");
  cmd->add_option("--state", o->state,
                  "file remembering the study's jobs (default var/studies/STUDY-ACCURACY.json)");
  cmd->add_option("--report", o->report,
                  "write DIR/REPRODUCTION.md and DIR/reproduction/results.json (e.g. docs)");
  cmd->add_option("--beside", o->beside,
                  "another preset's results.json of the study: its verdicts in a second column");
  cmd->add_flag("--no-wait", o->no_wait, "submit what can be submitted and return");
  cmd->add_option("--timeout", o->timeout, "stop following after 90s, 30m, 4h (exit 3)");
  cmd->add_flag("--json", o->json, "print the results as JSON instead of the report");
  cmd->callback([&exit_code, o, cmd] {
    std::string command = "granlab reproduce " + o->study + " --accuracy " + o->accuracy;
    for (const auto& s : o->sets) command += " --set " + s;
    if (!o->amplitudes.empty()) command += " --amplitudes " + o->amplitudes;
    if (o->no_sensitivity) command += " --no-sensitivity";
    if (o->no_causes) command += " --no-causes";
    if (o->hysteresis_seeds != 3)
      command += " --hysteresis-seeds " + std::to_string(o->hysteresis_seeds);
    if (o->hysteresis_wait != 64)
      command += " --hysteresis-wait " + std::to_string(o->hysteresis_wait);
    if (!o->report.empty()) command += " --report " + o->report;
    if (!o->beside.empty()) command += " --beside " + o->beside;
    (void)cmd;
    exit_code = guarded([&] { return reproduce(*o, command); });
  });
}

}  // namespace granlab::client
