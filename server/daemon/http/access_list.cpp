#include "http/access_list.hpp"

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "http/token_file.hpp"
#include "scene/sha256.hpp"

namespace granlab::daemon {

namespace {

bool same_hash(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= (unsigned char)(a[i] ^ b[i]);
  return diff == 0;
}

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 64) return false;
  for (unsigned char c : n)
    if (!(std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '@')) return false;
  return true;
}

}  // namespace

std::vector<NamedToken> parse_token_list(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::vector<NamedToken> out;
  for (int number = 1; std::getline(in, line); ++number) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r' || line.back() == '\t'))
      line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    const std::string where = "token_file " + path + " line " + std::to_string(number);
    if (w.size() == 1 && out.empty() && number == 1) {  // the single-token configuration
      out.push_back({"admin", Role::admin, sha256_hex(w[0])});
      continue;
    }
    if (w.size() != 3)
      throw std::runtime_error(where + ": has " + std::to_string(w.size()) +
                               " words; allowed: NAME ROLE sha256:HEX (granlabd --add-token), "
                               "or a bare token alone on the first line");
    if (!valid_name(w[0]))
      throw std::runtime_error(where + ": the name \"" + w[0] +
                               "\" is not 1-64 letters, digits or -_.@");
    const auto role = enum_from_name<Role>(w[1]);
    if (!role)
      throw std::runtime_error(where + ": the role \"" + w[1] + "\" is not " +
                               enum_choices<Role>());
    const std::string prefix = "sha256:";
    const std::string hex = w[2].rfind(prefix, 0) == 0 ? w[2].substr(prefix.size()) : "";
    if (hex.size() != 64 || hex.find_first_not_of("0123456789abcdef") != std::string::npos)
      throw std::runtime_error(where +
                               ": the third word is not sha256: and 64 lowercase hex "
                               "digits (the file holds tokens' hashes, not tokens)");
    for (const NamedToken& t : out)
      if (t.name == w[0]) throw std::runtime_error(where + ": the name " + w[0] + " twice");
    out.push_back({w[0], *role, hex});
  }
  if (out.empty()) throw std::runtime_error("token_file " + path + " holds no token");
  return out;
}

std::pair<std::string, std::string> new_token_line(const std::string& name, Role role) {
  if (!valid_name(name))
    throw std::runtime_error("the name \"" + name + "\" is not 1-64 letters, digits or -_.@");
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[32];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw std::runtime_error("cannot read /dev/urandom");
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string token;
  for (unsigned char b : bytes) token += alphabet[b & 63];  // 6 bits of each byte: 192 bits
  return {name + " " + to_string(role) + " sha256:" + sha256_hex(token), token};
}

struct AccessList::Impl {
  struct State {
    std::vector<NamedToken> tokens;
    std::filesystem::file_time_type modified{};
    std::uintmax_t size = 0;
  };
  std::string path;
  std::shared_ptr<const State> state = std::make_shared<State>();
  std::mutex mutex;
  std::chrono::steady_clock::time_point last_look{};

  void reload_if_changed() {
    if (path.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_look < std::chrono::seconds(1)) return;
    last_look = now;
    std::error_code ec;
    const auto modified = std::filesystem::last_write_time(path, ec);
    const auto size = ec ? 0 : std::filesystem::file_size(path, ec);
    if (ec) {
      spdlog::error("token_file {}: {}; the tokens read before stay in force", path, ec.message());
      return;
    }
    if (modified == state->modified && size == state->size) return;
    auto next = std::make_shared<State>();
    next->modified = modified;
    next->size = size;
    try {
      next->tokens = parse_token_list(read_private_file(path), path);
      spdlog::info("token_file {} read again: {} tokens", path, next->tokens.size());
    } catch (const std::exception& e) {
      spdlog::error("{}; the tokens read before stay in force", e.what());
      next->tokens = state->tokens;  // not read again until it changes again
    }
    state = std::move(next);
  }
};

AccessList::AccessList() : impl_(std::make_shared<Impl>()) {}

AccessList AccessList::single(const std::string& token) {
  AccessList a;
  auto s = std::make_shared<Impl::State>();
  s->tokens.push_back({"admin", Role::admin, sha256_hex(token)});
  a.impl_->state = std::move(s);
  return a;
}

AccessList AccessList::from_file(const std::string& path) {
  AccessList a;
  a.impl_->path = path;
  auto s = std::make_shared<Impl::State>();
  s->tokens = parse_token_list(read_private_file(path), path);
  s->modified = std::filesystem::last_write_time(path);
  s->size = std::filesystem::file_size(path);
  a.impl_->state = std::move(s);
  a.impl_->last_look = std::chrono::steady_clock::now();
  return a;
}

bool AccessList::open() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->state->tokens.empty();
}

std::optional<Caller> AccessList::find(const std::string& token) const {
  std::shared_ptr<const Impl::State> s;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->reload_if_changed();
    s = impl_->state;
  }
  const std::string hash = sha256_hex(token);
  std::optional<Caller> found;
  for (const NamedToken& t : s->tokens)  // every entry compared: the time says nothing
    if (same_hash(hash, t.sha256) && !found) found = Caller{t.name, t.role};
  return found;
}

}  // namespace granlab::daemon
