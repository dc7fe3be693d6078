#include "study_cost.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "scene/accuracy_presets.hpp"
#include "study_plan.hpp"

namespace granlab::client {

namespace {

using nlohmann::json;

// The part of the study an item belongs to, from its key.
std::string part_of(const std::string& key) {
  if (has_prefix(key, kFcSearchPrefix)) return "f_c searches (one per amplitude)";
  if (has_prefix(key, kSensitivityPrefix)) return "sensitivity searches at 3 cm";
  if (has_prefix(key, kCausePrefix)) return "candidate-cause searches at 3 cm";
  if (key == kHighEpsKey) return "high-ε sweep at 3 cm";
  if (has_prefix(key, kSlowHysteresisPrefix)) return "slow up/down chains";
  if (has_prefix(key, kHysteresisPrefix)) return "fast up/down chains";
  return "other";
}

json paper_preset_figures() {
  for (const auto& p : accuracy_presets())
    if (p.name == "paper") return p.figures;
  return json::object();
}

double run_cpu(const api::RunReply& r) {
  return r.cpu_seconds;
}

std::string hours(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%.0f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.2g h", s / 3600);
  return b;
}

// The paper preset's study, not run whole: a study at the paper's springs (stiff) scaled by what
// the paper preset's 3 cm search cost (measured, docs/ACCURACY.md) over that study's own.
std::string paper_estimate(const json& r, const json& beside) {
  const json* stiff = r["preset"] == "stiff" ? &r : nullptr;
  if (!stiff && beside.is_object() && beside["preset"] == "stiff") stiff = &beside;
  if (!stiff || !(*stiff)["cost"].contains("base_search_cpu_seconds")) return "";
  const json& c = (*stiff)["cost"];
  const double base = c["base_search_cpu_seconds"];
  const json paper = paper_preset_figures();
  if (!(base > 0) || !paper.value("cpu_seconds_per_amplitude", json()).is_number()) return "";
  const double ratio = paper["cpu_seconds_per_amplitude"].get<double>() / base;
  const double cpu = c["cpu_seconds"].get<double>() * ratio;
  const double serial = c["serial_seconds"].get<double>() * ratio;
  return "| paper preset, the same study (estimate) | " + hours(cpu) + " CPU; wall " +
         hours(std::max(cpu / 2, serial)) + " on 2 cores, " + hours(std::max(cpu / 64, serial)) +
         " on 64 |" + (beside.is_object() ? " |" : "") +
         "\n\nThe paper preset's row scales the stiff study by what the paper preset's 3 cm "
         "search cost (" +
         hours(paper["cpu_seconds_per_amplitude"]) +
         " CPU, measured, docs/ACCURACY.md) over the stiff study's own 3 cm search (" +
         hours(base) + "): ×" + std::to_string(int(std::lround(ratio))) +
         ". It does not fit on 2 cores; on a Slurm-backed granlabd (`granlabd --executor slurm`, "
         "docs/deploy.md) each run is a Slurm job that checkpoints, and `granlab reproduce "
         "ristow1997 --accuracy paper` resumes from the stored runs when called again.\n";
}

}  // namespace

json study_cost(const StudyStatus& status) {
  json parts = json::object();
  double cpu = 0, longest_chain = 0, base_wall = 0, base_cpu = 0, longest_search = 0;
  long long runs = 0, cached = 0, unpriced = 0;
  // A run served from the store cost nothing itself: it counts its source's CPU when the source
  // is one of the study's runs (else it is counted as unpriced).
  std::map<long long, double> computed;
  for (const auto& [key, job] : status.jobs)
    for (const api::RunReply& r : job.runs)
      if (!r.cached) computed[r.id] = run_cpu(r);
  for (const auto& [key, job] : status.jobs) {
    if (!job.ended_read) continue;
    double item = 0;
    for (const api::RunReply& r : job.runs) {
      ++runs;
      if (!r.cached) {
        item += run_cpu(r);
        continue;
      }
      ++cached;
      const auto it = r.cached_from ? computed.find(*r.cached_from) : computed.end();
      if (it != computed.end())
        item += it->second;
      else
        ++unpriced;
    }
    json& p = parts[part_of(key)];
    if (p.is_null()) p = {{"cpu_seconds", 0.0}, {"runs", 0}};
    p["cpu_seconds"] = p["cpu_seconds"].get<double>() + item;
    p["runs"] = p["runs"].get<int>() + int(job.runs.size());
    cpu += item;
    if (job.request.is_object() && job.request.value("chain", false))
      longest_chain = std::max(longest_chain, item);
    if (!has_prefix(key, kFcSearchPrefix)) continue;
    // A search's critical path: the runs one decision planned (the same creation time) run side
    // by side, each batch as long as its longest run, one batch after another. Not its measured
    // wall, which holds the pauses of a search resumed across sittings.
    std::map<std::string, double> batches;
    for (const api::RunReply& r : job.runs) {
      double c = run_cpu(r);
      if (r.cached) {
        const auto it = r.cached_from ? computed.find(*r.cached_from) : computed.end();
        c = it != computed.end() ? it->second : 0.0;
      }
      double& longest = batches[r.created];
      longest = std::max(longest, c);
    }
    double path = 0;
    for (const auto& [created, longest] : batches) path += longest;
    longest_search = std::max(longest_search, path);
    if (key == amplitude_key(kBaseAmplitude)) {
      base_cpu = item;
      base_wall = path;
    }
  }
  // The 3 cm search's critical path, then its longest chain, run for run; or the longest
  // search's, when that is longer (a study of other amplitudes has no 3 cm search).
  const double serial = std::max(base_wall + longest_chain, longest_search);
  json wall = json::object();
  for (int cores : {2, 64}) wall[std::to_string(cores)] = std::max(cpu / cores, serial);
  return {{"cpu_seconds", cpu},
          {"runs", runs},
          {"cached_runs", cached},
          {"cached_runs_unpriced", unpriced},
          {"by_part", parts},
          {"serial_seconds", serial},
          {"longest_chain_cpu_seconds", longest_chain},
          {"base_search_wall_seconds", base_wall},
          {"longest_search_wall_seconds", longest_search},
          {"base_search_cpu_seconds", base_cpu},
          {"wall_seconds", wall}};
}

void study_cost_markdown(std::ostream& out, const json& r, const json& beside) {
  const json& c = r["cost"];
  if (!c.is_object() || !c.contains("by_part")) return;
  const bool two =
      beside.is_object() && beside["cost"].is_object() && beside["cost"].contains("by_part");
  const std::string name = r["preset"], other = two ? beside["preset"].get<std::string>() : "";
  out << "\n## What the study costs, and where\n\nCPU of every run as measured when it was "
         "computed (a run served from the store counts its source's CPU; "
      << c.value("cached_runs_unpriced", 0)
      << " runs served from outside the study are not priced).\n\n| part | " << name
      << (two ? " | " + other : "") << " |\n|---|---:" << (two ? "|---:" : "") << "|\n";
  auto cell = [](const json& cost, const std::string& part) {
    if (!cost["by_part"].contains(part)) return std::string("not run");
    const json& p = cost["by_part"][part];
    return hours(p["cpu_seconds"]) + " CPU, " + std::to_string(p["runs"].get<int>()) + " runs";
  };
  std::vector<std::string> names;
  for (const auto& [part, p] : c["by_part"].items()) names.push_back(part);
  if (two)
    for (const auto& [part, p] : beside["cost"]["by_part"].items())
      if (std::find(names.begin(), names.end(), part) == names.end()) names.push_back(part);
  for (const auto& part : names)
    out << "| " << part << " | " << cell(c, part) << (two ? " | " + cell(beside["cost"], part) : "")
        << " |\n";
  auto total = [](const json& cost) {
    return "**" + hours(cost["cpu_seconds"]) + " CPU**, " +
           std::to_string(cost["runs"].get<long long>()) + " runs";
  };
  auto wall = [](const json& cost, const char* cores) {
    return cost.contains("wall_seconds") ? hours(cost["wall_seconds"][cores]) : std::string("—");
  };
  out << "| total | " << total(c) << (two ? " | " + total(beside["cost"]) : "") << " |\n"
      << "| wall on 2 cores (estimate) | " << wall(c, "2")
      << (two ? " | " + wall(beside["cost"], "2") : "") << " |\n"
      << "| wall on 64 cores, Slurm (estimate) | " << wall(c, "64")
      << (two ? " | " + wall(beside["cost"], "64") : "") << " |\n"
      << paper_estimate(r, two ? beside : json())
      << "\nWall estimates: the larger of CPU / cores and the serial part: the 3 cm search's "
         "critical path (each batch of runs it planned together as long as its longest run, the "
         "batches one after another) plus the longest chained sweep, whose runs follow one "
         "another, or the longest search's critical path if that is longer ("
      << hours(c["serial_seconds"]) << " here).\n";
}

}  // namespace granlab::client
