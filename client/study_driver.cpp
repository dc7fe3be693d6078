#include "study_driver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "scene/json_bounded_parse.hpp"

namespace granlab::client {

namespace {

using Clock = std::chrono::steady_clock;

bool terminal(const std::string& state) {
  return state == "succeeded" || state == "failed" || state == "cancelled";
}

nlohmann::json get_json(DaemonClient& c, const std::string& target) {
  const ApiReply r = c.get(target);
  if (!r.ok())
    throw ServerRefused(r.status,
                        "GET " + target + ": HTTP " + std::to_string(r.status) + " " + r.body);
  return r.json();
}

}  // namespace

std::string default_study_state(const StudyPlan& plan) {
  return "var/studies/" + plan.name + "-" + plan.options.accuracy + ".json";
}

StudyDriver::StudyDriver(DaemonClient& client, StudyPlan plan, std::string state_path)
    : client_(client), plan_(std::move(plan)), state_path_(std::move(state_path)) {
  status_.items = int(plan_.items.size());
  load_state();
}

void StudyDriver::load_state() {
  std::ifstream in(state_path_);
  if (!in) return;
  nlohmann::json j;
  try {
    j = parse_json_bounded(std::string(std::istreambuf_iterator<char>(in), {}));
  } catch (const std::exception& e) {
    throw std::runtime_error("the study's state file " + state_path_ +
                             " is not JSON (remove it to start the study afresh): " + e.what());
  }
  if (j.value("study", "") != plan_.name) return;
  const nlohmann::json items = j.value("items", nlohmann::json::object());
  for (const auto& [key, item] : items.items()) {
    const StudyItem* planned = plan_.find(key);
    if (!planned || !item.contains("job")) continue;
    // A job of another plan (another accuracy, other --set fields) is not this item's.
    if (!planned->request.is_null() && item["request"] != planned->request) continue;
    StudyJob job;
    job.id = item["job"];
    job.request = item["request"];
    status_.jobs[key] = job;
  }
}

void StudyDriver::save_state() const {
  nlohmann::json items = nlohmann::json::object();
  for (const auto& [key, job] : status_.jobs)
    if (job.id > 0) items[key] = {{"job", job.id}, {"request", job.request}};
  const nlohmann::json j = {{"study", plan_.name},
                            {"accuracy", plan_.options.accuracy},
                            {"server", client_.address().url()},
                            {"items", items}};
  const std::filesystem::path path(state_path_);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::string tmp = state_path_ + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write the study's state file " + tmp);
  }
  std::filesystem::rename(tmp, path);  // never a half-written state
}

void StudyDriver::submit_ready() {
  for (const StudyItem& item : plan_.items) {
    StudyJob& job = status_.jobs[item.key];
    if (job.id > 0 || !job.note.empty()) continue;
    nlohmann::json request = item.request;
    if (request.is_null()) {
      const auto before = status_.jobs.find(item.after);
      if (before == status_.jobs.end() || !terminal(before->second.state)) continue;
      if (before->second.state == "succeeded" && before->second.result)
        request = item.plan_after(*before->second.result);
      if (request.is_null()) {
        job.note = "not planned: " + item.after + " ended " + before->second.state +
                   " without an f_c to plan from";
        continue;
      }
    }
    const ApiReply r = client_.post("/v1/jobs", request);
    if (r.status != 202)
      throw ServerRefused(r.status, "the study's job " + item.key + " was refused: HTTP " +
                                        std::to_string(r.status) + " " + r.body);
    job.id = r.json()["id"];
    job.request = request;
    job.state = "queued";
    save_state();
  }
}

void StudyDriver::refresh() {
  status_.ended = 0;
  for (auto& [key, job] : status_.jobs) {
    if (job.id > 0 && !terminal(job.state)) {
      const ApiReply r = client_.get("/v1/jobs/" + std::to_string(job.id));
      if (r.status == 404) {  // another database: submit it again
        job = StudyJob{};
        continue;
      }
      if (!r.ok())
        throw ServerRefused(r.status, "GET /v1/jobs/" + std::to_string(job.id) + ": HTTP " +
                                          std::to_string(r.status));
      const auto body = r.json();
      job.state = body["state"];
      job.progress = body["progress"];
      if (job.state == "cancelled") {  // cancelled by someone: the study submits it again
        job = StudyJob{};
        continue;
      }
    }
    if (job.id > 0 && terminal(job.state) && !job.ended_read) {
      const std::string path = "/v1/jobs/" + std::to_string(job.id);
      const ApiReply res = client_.get(path + "/result");
      if (res.ok()) job.result = api::job_result_from_json(res.json());
      job.runs = api::run_list_from_json(get_json(client_, path + "/runs"));
      // The slow chains are read cycle by cycle (waiting times, relaxation): each run's
      // per-cycle means from its summary.
      if (has_prefix(key, kSlowHysteresisPrefix))
        for (api::RunReply& run : job.runs)
          api::read_run_cycles(run, get_json(client_, "/v1/runs/" + std::to_string(run.id)));
      job.ended_read = true;
    }
    if ((job.id > 0 && terminal(job.state)) || !job.note.empty()) ++status_.ended;
  }
}

void StudyDriver::show(FollowDisplay display, double rate) {
  if (display == FollowDisplay::quiet) return;
  int runs_done = 0, runs_planned = 0;
  double done = 0, planned = 0;
  bool more = false;
  for (const auto& [key, job] : status_.jobs) {
    if (job.progress.is_null()) continue;
    runs_done += job.progress["runs_done"].get<int>();
    runs_planned += job.progress["runs_planned"].get<int>();
    done += job.progress["steps_done"].get<double>();
    planned += job.progress["steps_planned"].get<double>();
    more = more || job.progress.value("more_runs_possible", false);
  }
  int waiting = 0;  // items without a job yet: waiting for another's result
  for (const StudyItem& item : plan_.items) {
    const auto it = status_.jobs.find(item.key);
    if (it == status_.jobs.end() || (it->second.id == 0 && it->second.note.empty())) ++waiting;
  }
  char line[240];
  std::snprintf(line, sizeof line,
                "study %s (%s): jobs %d/%d ended%s, runs %d/%d%s, steps %.3g of %.3g%s, ETA %s",
                plan_.name.c_str(), plan_.options.accuracy.c_str(), status_.ended, status_.items,
                waiting > 0 ? (", " + std::to_string(waiting) + " not yet planned").c_str() : "",
                runs_done, runs_planned, more || waiting ? "+" : "", done, planned,
                more || waiting ? "+" : "",
                rate > 0 ? duration_text(std::max(0.0, planned - done) / rate).c_str() : "?");
  if (display == FollowDisplay::bar)
    std::cerr << "\r\033[K" << line << std::flush;
  else
    std::cerr << line << "\n";
}

StudyStatus StudyDriver::run(bool wait, FollowDisplay display, double timeout) {
  const auto start = Clock::now();
  auto last_line = Clock::time_point{};
  double first_done = -1, rate = 0;
  for (;;) {
    refresh();
    submit_ready();
    refresh();
    double done = 0;
    for (const auto& [key, job] : status_.jobs)
      if (!job.progress.is_null()) done += job.progress["steps_done"].get<double>();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (first_done < 0) first_done = done;
    if (elapsed > 5) rate = (done - first_done) / elapsed;  // measured here, cached runs aside
    const auto now = Clock::now();
    if (display == FollowDisplay::bar || status_.finished() || !wait ||
        now - last_line > std::chrono::seconds(30)) {
      show(display, rate);
      last_line = now;
    }
    if (status_.finished() || !wait) break;
    if (timeout > 0 && elapsed > timeout) break;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  if (display == FollowDisplay::bar) std::cerr << "\n";
  return status_;
}

}  // namespace granlab::client
