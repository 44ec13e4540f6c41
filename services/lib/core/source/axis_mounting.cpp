#include "mwd/core/axis_mounting.hpp"

#include <cctype>

namespace mwd::core {
namespace {

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  return text;
}

}  // namespace

Result<AxisMounting> AxisMounting::parse(std::string_view text) {
  AxisMounting mounting;
  std::array<bool, 3> used{false, false, false};
  std::string_view rest = text;
  for (int tool_axis = 0; tool_axis < 3; ++tool_axis) {
    const std::size_t comma = rest.find(',');
    std::string_view token = trim(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    if (comma == std::string_view::npos && tool_axis < 2) {
      return Status{StatusCode::kParseError,
                    "mounting '" + std::string(text) + "' must name three axes, e.g. +x,+y,+z"};
    }
    double sign = 1.0;
    if (!token.empty() && (token.front() == '+' || token.front() == '-')) {
      sign = token.front() == '-' ? -1.0 : 1.0;
      token.remove_prefix(1);
    }
    if (token.size() != 1 || std::tolower(static_cast<unsigned char>(token[0])) < 'x' ||
        std::tolower(static_cast<unsigned char>(token[0])) > 'z') {
      return Status{StatusCode::kParseError, "mounting '" + std::string(text) +
                                                 "': each axis must be x, y or z with an "
                                                 "optional sign"};
    }
    const int source = std::tolower(static_cast<unsigned char>(token[0])) - 'x';
    if (used[source]) {
      return Status{StatusCode::kParseError,
                    "mounting '" + std::string(text) + "' names an axis twice"};
    }
    used[source] = true;
    mounting.source_[tool_axis] = source;
    mounting.sign_[tool_axis] = sign;
  }
  if (!trim(rest).empty()) {
    return Status{StatusCode::kParseError,
                  "mounting '" + std::string(text) + "' names more than three axes"};
  }
  return mounting;
}

std::string AxisMounting::to_string() const {
  std::string text;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis > 0) text += ',';
    text += sign_[axis] < 0 ? '-' : '+';
    text += static_cast<char>('x' + source_[axis]);
  }
  return text;
}

InclinometerAngles AxisMounting::to_tool(const InclinometerAngles& sensor) const {
  const double sensor_deg[2] = {sensor.alpha_x_deg, sensor.alpha_y_deg};
  // Only called when z maps to z, so x and y draw on the two inclinometer axes.
  return {sign_[0] * sensor_deg[source_[0] & 1], sign_[1] * sensor_deg[source_[1] & 1]};
}

}  // namespace mwd::core
