#pragma once
// SVG to PNG through an installed converter (rsvg-convert, from librsvg), run as a child
// process. The project bundles none: without one on PATH there is no PNG.

#include <optional>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::survey {

inline constexpr const char* kPngConverter = "rsvg-convert";

// The converter's path when an executable of that name is on PATH.
std::optional<std::string> find_png_converter();

// Runs `converter -f png -o png_path svg_path`. kIoError when it cannot be started or exits
// non-zero (its own message went to stderr).
core::Status convert_svg_to_png(const std::string& converter, const std::string& svg_path,
                                const std::string& png_path);

}  // namespace mwd::survey
