// The identity of a scene's settled layer: SHA-256 of the canonical scene without what only
// the drive reads (drive.amplitude, drive.frequency, the run's cycles, samples, early stop and
// step limit), together with the derived numbers settling uses that may depend on the drive
// (dt and gamma_s: "auto" calibrates dt against the run's length, and a Hertz contact's
// duration is taken at the drive's impact speed), and the engine version. Two scenes of one
// key settle to the same bits, so a settled layer is stored once and reused (docs/engine.md).
#pragma once

#include <string>

#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

std::string settle_key(const Scene& scene);  // 64 hex digits
// The same, with the scene's derive_run_parameters() given (it may calibrate dt: costly).
std::string settle_key(const Scene& scene, const RunParameters& params);

}  // namespace granlab
