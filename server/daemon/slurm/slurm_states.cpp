#include "slurm/slurm_states.hpp"

#include <array>
#include <charconv>

namespace granlab::daemon {

namespace {

std::string_view first_word(std::string_view s) {
  const auto end = s.find(' ');
  return end == std::string_view::npos ? s : s.substr(0, end);
}

std::optional<std::int64_t> to_int(std::string_view s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto at = line.find(sep);
    out.push_back(line.substr(0, at));
    if (at == std::string_view::npos) return out;
    line.remove_prefix(at + 1);
  }
}

template <class F>
void for_lines(std::string_view text, F f) {
  while (!text.empty()) {
    const auto end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty()) f(line);
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
}

std::vector<SlurmJobLine> parse_lines(std::string_view text, bool with_exit_code) {
  std::vector<SlurmJobLine> out;
  for_lines(text, [&](std::string_view line) {
    const auto f = split(line, '|');
    if (f.size() < 4) return;
    // An array task or a job step ("123_4", "123.batch") is not one of ours: whole jobs only.
    const auto id = to_int(f[0]);
    if (!id) return;
    SlurmJobLine l;
    l.job_id = *id;
    l.name = std::string(f[1]);
    l.state = std::string(f[2]);
    if (with_exit_code) {
      l.exit_code = std::string(f[3]);
      if (f.size() > 4) l.reason = std::string(f[4]);
    } else {
      l.reason = std::string(f[3]);
    }
    out.push_back(std::move(l));
  });
  return out;
}

}  // namespace

SlurmPhase slurm_phase(std::string_view state) {
  const std::string_view s = first_word(state);  // "CANCELLED by 0"
  static constexpr std::array active{"PENDING",       "RUNNING",     "REQUEUED",   "REQUEUE_FED",
                                     "REQUEUE_HOLD",  "CONFIGURING", "COMPLETING", "RESIZING",
                                     "SUSPENDED",     "STOPPED",     "SIGNALING",  "STAGE_OUT",
                                     "RESV_DEL_HOLD", "SPECIAL_EXIT"};
  for (const char* a : active)
    if (s == a) return SlurmPhase::active;
  if (s == "COMPLETED") return SlurmPhase::completed;
  if (s == "TIMEOUT" || s == "PREEMPTED" || s == "NODE_FAIL" || s == "BOOT_FAIL")
    return SlurmPhase::stopped;
  if (s == "CANCELLED") return SlurmPhase::cancelled;
  return SlurmPhase::failed;
}

const char* to_string(SlurmPhase p) {
  switch (p) {
    case SlurmPhase::active:
      return "active";
    case SlurmPhase::completed:
      return "completed";
    case SlurmPhase::stopped:
      return "stopped";
    case SlurmPhase::failed:
      return "failed";
    case SlurmPhase::cancelled:
      return "cancelled";
  }
  return "?";
}

std::vector<SlurmJobLine> parse_squeue(std::string_view text) {
  return parse_lines(text, false);
}

std::vector<SlurmJobLine> parse_sacct(std::string_view text) {
  return parse_lines(text, true);
}

std::optional<SlurmJobLine> find_job(const std::vector<SlurmJobLine>& lines,
                                     const std::string& name, std::int64_t job_id) {
  std::optional<SlurmJobLine> newest;
  for (const auto& l : lines) {
    if (l.name != name) continue;
    if (job_id > 0 && l.job_id == job_id) return l;
    if (job_id <= 0 && (!newest || l.job_id > newest->job_id)) newest = l;
  }
  return newest;
}

std::optional<std::int64_t> parse_sbatch_job_id(std::string_view out) {
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.remove_suffix(1);
  return to_int(out.substr(0, out.find(';')));
}

}  // namespace granlab::daemon
