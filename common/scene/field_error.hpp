// A problem with one field of a user's input: where it is, what was given, what is allowed.
// Every refusal in granlab (scene, job body, CSV) is a list of these.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace granlab {

struct FieldError {
  std::string path;     // e.g. "drive.frequency"; "" for the document as a whole
  std::string value;    // the value given, as JSON text ("missing" when absent)
  std::string allowed;  // what would have been accepted, in words

  std::string message() const;  // "drive.frequency: got -1; allowed: a number > 0 (Hz)"
};

class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(std::vector<FieldError> errors);
  const std::vector<FieldError>& errors() const { return errors_; }

 private:
  std::vector<FieldError> errors_;
};

}  // namespace granlab
