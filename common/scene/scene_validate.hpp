// Range and consistency checks on a scene that parsed: each problem appends a FieldError.
// Checks that need derived quantities (the stability bound of dt, the cost) are in
// engine/run_parameters.hpp, check_feasible().
#pragma once

#include <vector>

#include "scene/field_error.hpp"
#include "scene/scene.hpp"

namespace granlab {

void validate_scene(const Scene& scene, std::vector<FieldError>& errors);

}  // namespace granlab
