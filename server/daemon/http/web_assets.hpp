// The dashboard's files (server/daemon/web), compiled into granlabd by
// cmake/embed_web_assets.cmake: a lab server is often offline, so nothing comes from a CDN.
#pragma once

#include <string_view>
#include <vector>

#include "http/http_message.hpp"

namespace granlab::daemon {

struct WebAsset {
  std::string_view path;  // "/" or "/ui/<file>"
  std::string_view content_type;
  std::string_view body;
};

const std::vector<WebAsset>& web_assets();

// The asset served at `path`, or nullptr.
const WebAsset* find_web_asset(std::string_view path);

// GET: the file, with a Content-Security-Policy that lets the page load only from this
// server (so an edit adding a CDN fails in the browser test). Other methods: 405.
HttpResponse serve_web_asset(const HttpRequest& req, const WebAsset& asset);

}  // namespace granlab::daemon
