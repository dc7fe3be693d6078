// GET /v1/runs/{id}/frames and /v1/runs/{id}/frames/{k}: a run's particle frames (the scene's
// output.snapshots), listed, and one as ParaView PolyData (.vtp) or LAMMPS dump text. A run
// served from the cache shows its source run's frames, and says so.
#include <sstream>

#include "http/api_handler.hpp"
#include "http/problem_response.hpp"
#include "snapshot/snapshot_files.hpp"
#include "store/frame_store.hpp"

namespace granlab::daemon {

HttpResponse ApiHandler::run_frames(std::int64_t id) {
  const auto run = jobs_.run(id);
  if (!run) return problem(404, "no such run", "there is no run " + std::to_string(id));
  const std::int64_t source = run->cached_from.value_or(run->id);
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameInfo& f : FrameStore(db_).list(source))
    frames.push_back({{"k", f.k},
                      {"step", f.step},
                      {"time", f.time},
                      {"cycle", f.cycle},
                      {"phase", f.phase},
                      {"grains", f.grains}});
  HttpResponse r;
  r.body = nlohmann::json{
      {"run_id", run->id},
      {"source_run_id", source},
      {"count", frames.size()},
      {"frames",
       frames}}.dump();
  if (source != run->id) r.headers.emplace_back("X-Granlab-Source-Run", std::to_string(source));
  return r;
}

HttpResponse ApiHandler::run_frame(std::int64_t id, std::int64_t k, const RequestTarget& t) {
  std::string format = "vtp";
  for (const auto& [key, v] : t.query) {
    if (key == "format" && (v == "vtp" || v == "dump" || v == "bottom_vtp"))
      format = v;
    else if (key == "format")
      return validation_problem(
          400, "bad query parameter",
          {{"format", "\"" + v + "\"",
            "vtp (ParaView), dump (LAMMPS, OVITO) or bottom_vtp (the bottom row at this frame)"}});
    else
      return validation_problem(400, "bad query parameter",
                                {{key, "\"" + v + "\"", "not a parameter here (format)"}});
  }
  const auto run = jobs_.run(id);
  if (!run) return problem(404, "no such run", "there is no run " + std::to_string(id));
  const std::int64_t source = run->cached_from.value_or(run->id);
  const auto frame = FrameStore(db_).get(source, k);
  if (!frame)
    return problem(404, "no such frame",
                   "run " + std::to_string(id) + " has no frame " + std::to_string(k) +
                       " (GET /v1/runs/" + std::to_string(id) + "/frames lists them)");
  std::ostringstream out;
  HttpResponse r;
  if (format == "vtp" || format == "bottom_vtp") {
    if (format == "vtp")
      snapshot::write_vtp(out, *frame);
    else
      snapshot::write_bottom_vtp(out, *frame);  // moves with the drive in the lab frame
    r.content_type = "application/xml";
  } else {
    double top = 0;
    for (std::size_t i = 0; i < frame->y.size(); ++i)
      top = std::max(top, frame->y[i] + frame->radius[i]);
    const double length = nlohmann::json::parse(run->scene).at("channel").at("length");
    snapshot::write_dump(out, *frame, length, top);
    r.content_type = "text/plain";
  }
  r.body = out.str();
  if (source != run->id) r.headers.emplace_back("X-Granlab-Source-Run", std::to_string(source));
  return r;
}

}  // namespace granlab::daemon
