#pragma once

#include <stdexcept>
#include <string>

namespace rbpf::mapper {

// Bad input from a user-supplied file or flag (config, log, map, relations). The message names
// the file, line or key and what is wrong; applications print it as one line and exit with 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rbpf::mapper
