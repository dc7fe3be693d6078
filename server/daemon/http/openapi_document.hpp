// The OpenAPI 3 description of the API (http/openapi.json, compiled in). A test checks that
// its paths and methods are exactly the handler's routes.
#pragma once

#include <nlohmann/json.hpp>

namespace granlab::daemon {
const nlohmann::json& openapi_document();
}
