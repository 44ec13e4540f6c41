#pragma once
// A whole text file read at once, with the error a user can act on.

#include <string>

#include "mwd/core/status.hpp"

namespace mwd::common {

// Fails (kIoError) naming `what` and the path when the file cannot be opened or read (a
// directory included).
core::Result<std::string> read_text_file(const std::string& path, const std::string& what);

}  // namespace mwd::common
