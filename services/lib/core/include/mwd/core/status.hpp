#pragma once
// The core's failures are the base library's Status and Result (mwd/base/status.hpp), under the
// names the core's callers have always used.

#include "mwd/base/status.hpp"

namespace mwd::core {

using base::Result;
using base::Status;
using base::StatusCode;

}  // namespace mwd::core
