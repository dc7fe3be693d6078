// The identity of a scene's settled layer: SHA-256 of the canonical scene without what only
// the drive reads (drive.amplitude, drive.frequency, the run's cycles, samples, early stop and
// step limit), together with the derived numbers settling may read (RunParameters but the
// drive's phase counts and the stability bound), some of which depend on the drive: "auto"
// picks dt among those stable over the run's planned steps, and a Hertz contact's duration
// (so dt and gamma_s) is taken at the drive's impact speed; and the engine version. Two
// scenes of one key settle to the same bits, so a layer is stored once and reused.
#pragma once

#include <string>

#include "engine/run_parameters.hpp"
#include "scene/scene.hpp"

namespace granlab {

std::string settle_key(const Scene& scene);  // 64 hex digits
// The same, with the scene's derive_run_parameters() given (it may calibrate dt: costly).
std::string settle_key(const Scene& scene, const RunParameters& params);

}  // namespace granlab
