#pragma once
// Survey tool error models as text: the ISCWSA terms table (one row per term of a model, with
// at least the columns model_rev, code, wt_fn, magnitude, units and propagation; every other
// column is ignored), as installed in deploy/iscwsa/model_terms.csv.
// Fails with kParseError on bad content (naming the line), kIoError when a file cannot be read.

#include <istream>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/core/survey/error_model.hpp"

namespace mwd::common {

// Every model in the table, in the order of their first row; terms in row order.
core::Result<std::vector<core::survey::ErrorModel>> read_error_models(std::istream& in);
core::Result<std::vector<core::survey::ErrorModel>> load_error_models(const std::string& path);

// The model of that name; kInvalidArgument listing the names there are.
core::Result<core::survey::ErrorModel> find_error_model(
    const std::vector<core::survey::ErrorModel>& models, const std::string& name);

}  // namespace mwd::common
