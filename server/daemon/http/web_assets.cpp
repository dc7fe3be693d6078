#include "http/web_assets.hpp"

#include "http/problem_response.hpp"

namespace granlab::daemon {

const WebAsset* find_web_asset(std::string_view path) {
  for (const WebAsset& a : web_assets())
    if (a.path == path) return &a;
  return nullptr;
}

HttpResponse serve_web_asset(const HttpRequest& req, const WebAsset& asset) {
  if (req.method != "GET") {
    HttpResponse r =
        problem(405, "method not allowed",
                req.method + " " + std::string(asset.path) + " is not served; allowed: GET");
    r.headers.emplace_back("Allow", "GET");
    return r;
  }
  HttpResponse r;
  r.content_type = std::string(asset.content_type);
  r.body = std::string(asset.body);
  r.headers.emplace_back("Content-Security-Policy",
                         "default-src 'self'; img-src 'self' data:; object-src 'none'; "
                         "base-uri 'none'; frame-ancestors 'none'");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Cache-Control", "no-cache");  // a new granlabd's page at once
  return r;
}

}  // namespace granlab::daemon
