#include "plot_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "mwd/core/angles.hpp"

namespace mwd::survey {
namespace {

constexpr double kWidth = 800.0, kHeight = 800.0;
constexpr double kLeft = 90.0, kRight = 30.0, kTop = 60.0, kBottom = 70.0;

std::string num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  return buffer;
}

std::string label_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", std::fabs(value) < 1e-9 ? 0.0 : value);
  return buffer;
}

std::string xml_escape(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

// A 1-2-5 step giving about `count` intervals over span.
double nice_step(double span, int count) {
  const double raw = span / count;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

struct Point2 {
  double x, y;
};

// One view: data x across, data y up (or down when y_down), the same scale on both.
class View {
 public:
  View(const std::vector<Point2>& data, bool y_down) : y_down_(y_down) {
    double x0 = data.front().x, x1 = x0, y0 = data.front().y, y1 = y0;
    for (const Point2& p : data) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    // a straight or single-station path still needs an area to draw in
    const double span = std::max({x1 - x0, y1 - y0, 1.0});
    const double pad = 0.05 * span;
    x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
    scale_ = std::min(w / (x1 - x0), h / (y1 - y0));
    // centre the data's box in the drawing area; widen the ranges to fill it
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0_ = cx - 0.5 * w / scale_, x1_ = cx + 0.5 * w / scale_;
    y0_ = cy - 0.5 * h / scale_, y1_ = cy + 0.5 * h / scale_;
  }
  double px(double x) const { return kLeft + (x - x0_) * scale_; }
  double py(double y) const {
    return y_down_ ? kTop + (y - y0_) * scale_ : kHeight - kBottom - (y - y0_) * scale_;
  }

  void grid(std::ostringstream& svg) const {
    const double step = nice_step(std::max(x1_ - x0_, y1_ - y0_), 8);
    svg << "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
    for (double x = std::ceil(x0_ / step) * step; x <= x1_; x += step) {
      svg << "<line x1=\"" << num(px(x)) << "\" y1=\"" << num(kTop) << "\" x2=\"" << num(px(x))
          << "\" y2=\"" << num(kHeight - kBottom) << "\"/>\n";
    }
    for (double y = std::ceil(y0_ / step) * step; y <= y1_; y += step) {
      svg << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(py(y)) << "\" x2=\""
          << num(kWidth - kRight) << "\" y2=\"" << num(py(y)) << "\"/>\n";
    }
    svg << "</g>\n<g class=\"ticks\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#333\">\n";
    for (double x = std::ceil(x0_ / step) * step; x <= x1_; x += step) {
      svg << "<text x=\"" << num(px(x)) << "\" y=\"" << num(kHeight - kBottom + 18)
          << "\" text-anchor=\"middle\">" << label_number(x) << "</text>\n";
    }
    for (double y = std::ceil(y0_ / step) * step; y <= y1_; y += step) {
      svg << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(py(y) + 4)
          << "\" text-anchor=\"end\">" << label_number(y) << "</text>\n";
    }
    svg << "</g>\n<rect x=\"" << num(kLeft) << "\" y=\"" << num(kTop) << "\" width=\""
        << num(kWidth - kLeft - kRight) << "\" height=\"" << num(kHeight - kTop - kBottom)
        << "\" fill=\"none\" stroke=\"#333\"/>\n";
  }

 private:
  bool y_down_;
  double scale_ = 1.0;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
};

std::string draw(const PlotInput& input, const std::vector<Point2>& stations,
                 const std::optional<Point2>& tie_on, bool y_down, const std::string& heading,
                 const std::string& x_label, const std::string& y_label) {
  std::vector<Point2> all = stations;
  if (tie_on) all.insert(all.begin(), *tie_on);
  if (all.empty()) all.push_back({0.0, 0.0});
  const View view(all, y_down);
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << kWidth
      << "\" height=\"" << kHeight << "\" viewBox=\"0 0 " << kWidth << " " << kHeight << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  view.grid(svg);
  const std::string title = input.title.empty() ? heading : input.title + ": " + heading;
  svg << "<g font-family=\"sans-serif\" fill=\"#000\">\n"
      << "<text x=\"" << num(kWidth / 2) << "\" y=\"30\" text-anchor=\"middle\" font-size=\"18\">"
      << xml_escape(title) << "</text>\n"
      << "<text x=\"" << num(kLeft + (kWidth - kLeft - kRight) / 2) << "\" y=\""
      << num(kHeight - 20) << "\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(x_label)
      << "</text>\n"
      << "<text x=\"20\" y=\"" << num(kTop + (kHeight - kTop - kBottom) / 2)
      << "\" text-anchor=\"middle\" font-size=\"14\" transform=\"rotate(-90 20 "
      << num(kTop + (kHeight - kTop - kBottom) / 2) << ")\">" << xml_escape(y_label)
      << "</text>\n</g>\n";
  if (all.size() > 1) {
    svg << "<polyline class=\"path\" fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\" "
           "points=\"";
    for (std::size_t i = 0; i < all.size(); ++i) {
      svg << (i ? " " : "") << num(view.px(all[i].x)) << "," << num(view.py(all[i].y));
    }
    svg << "\"/>\n";
  }
  if (tie_on) {
    svg << "<rect class=\"tie-on\" x=\"" << num(view.px(tie_on->x) - 5) << "\" y=\""
        << num(view.py(tie_on->y) - 5)
        << "\" width=\"10\" height=\"10\" fill=\"none\" stroke=\"#000\"><title>tie-on, md "
        << label_number(input.tie_on->md) << "</title></rect>\n";
  }
  svg << "<g class=\"stations\" fill=\"#d9480f\">\n";
  for (std::size_t i = 0; i < stations.size(); ++i) {
    svg << "<circle class=\"station\" cx=\"" << num(view.px(stations[i].x)) << "\" cy=\""
        << num(view.py(stations[i].y)) << "\" r=\"3\"><title>md "
        << label_number(input.points[i].md) << "</title></circle>\n";
  }
  svg << "</g>\n</svg>\n";
  return svg.str();
}

}  // namespace

std::string plan_view_svg(const PlotInput& input) {
  std::vector<Point2> stations;
  for (const auto& p : input.points) stations.push_back({p.east, p.north});
  std::optional<Point2> tie_on;
  if (input.tie_on) tie_on = Point2{input.tie_on->east, input.tie_on->north};
  return draw(input, stations, tie_on, false, "plan view (" + input.north_name + " north)",
              "East (" + input.unit + ")", "North (" + input.unit + ")");
}

std::string vertical_section_svg(const PlotInput& input) {
  std::vector<Point2> stations;
  for (const auto& p : input.points) stations.push_back({p.vs, p.tvd});
  std::optional<Point2> tie_on;
  if (input.tie_on) {
    const double a = core::deg_to_rad(input.vs_azimuth_deg);
    tie_on = Point2{(input.tie_on->north - input.origin_north) * std::cos(a) +
                        (input.tie_on->east - input.origin_east) * std::sin(a),
                    input.tie_on->tvd};
  }
  return draw(input, stations, tie_on, true,
              "vertical section on " + label_number(input.vs_azimuth_deg) + " deg",
              "Vertical section (" + input.unit + ")", "TVD (" + input.unit + ")");
}

}  // namespace mwd::survey
