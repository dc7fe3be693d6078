#include "scene/field_error.hpp"

namespace granlab {

std::string FieldError::message() const {
  std::string m = path.empty() ? std::string("input") : path;
  m += ": got " + value + "; allowed: " + allowed;
  return m;
}

static std::string join(const std::vector<FieldError>& errors) {
  std::string all;
  for (const auto& e : errors) {
    if (!all.empty()) all += '\n';
    all += e.message();
  }
  return all;
}

InvalidInput::InvalidInput(std::vector<FieldError> errors)
    : std::runtime_error(join(errors)), errors_(std::move(errors)) {}

}  // namespace granlab
