#pragma once
// The report of mwd-pipeline-latency: a table on stdout (each rig run beside the relay run of the
// same tool count, as a p50 ratio; resident memory; the targets as measured) and the same
// figures as JSON. Nothing here fails.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "latency_run.hpp"

namespace mwd::bench {

// /proc/loadavg's three figures, "1.02 0.87 0.55".
std::string load_average();

void print_report(const Context& ctx, const std::vector<RunResult>& runs,
                  const std::optional<AcquisitionResult>& acquisition,
                  const std::string& load_before, const std::string& load_after);

nlohmann::json report_json(const Context& ctx, const std::vector<RunResult>& runs,
                           const std::optional<AcquisitionResult>& acquisition,
                           const std::string& load_before, const std::string& load_after);

}  // namespace mwd::bench
