#include "trajectory_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kazeslam/io/image_file.hpp"

namespace kazeslam::cli {

namespace {

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGridGrey(225, 225, 225);
const cv::Scalar kGroundTruthGrey(150, 150, 150);
const cv::Scalar kErrorLineBlue(170, 80, 20);
const cv::Scalar kRmseRed(40, 40, 210);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr int kWidth = 1000;
constexpr int kMarginLeft = 80;
constexpr int kMarginRight = 150;  // room for the colour bar
constexpr int kTopViewHeight = 700;
constexpr int kTimelineHeight = 260;
// Error ranges are widened to these so that a near-perfect estimate shows as uniformly low, not as
// rounding noise spread over the whole colour map, and the labels stay short.
constexpr double kSmallestColourRange = 1e-4;  // metres
constexpr double kSmallestErrorAxis = 1e-3;    // metres
constexpr int kPanelGap = 70;  // room for the tick labels below a panel and the title above the next

// Maps [lo, hi] in metres or seconds onto pixels [first_pixel, last_pixel] (which may run backwards).
struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  int first_pixel = 0;
  int last_pixel = 1;

  int to_pixel(double value) const {
    return first_pixel + static_cast<int>(std::lround((value - lo) / (hi - lo) * (last_pixel - first_pixel)));
  }
};

// 1, 2 or 5 times a power of ten, giving about `count` ticks over `range`.
double tick_step(double range, int count) {
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * power >= raw) return factor * power;
  }
  return 10.0 * power;
}

std::string format_number(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << (std::abs(value) < 1e-12 ? 0.0 : value);
  return out.str();
}

void put_text(cv::Mat& canvas, const std::string& text, cv::Point origin, const cv::Scalar& colour = kBlack) {
  cv::putText(canvas, text, origin, kFont, kFontScale, colour, 1, cv::LINE_AA);
}

// Grid lines and labelled ticks of both axes over the rectangle they span, the horizontal axis's label
// below it and the title (which names the vertical axis) above it.
void draw_axes(cv::Mat& canvas, const Axis& horizontal, const Axis& vertical, const std::string& horizontal_label,
               const std::string& title) {
  const cv::Rect frame(cv::Point(horizontal.first_pixel, vertical.last_pixel),
                       cv::Point(horizontal.last_pixel, vertical.first_pixel));
  for (const bool is_horizontal : {true, false}) {
    const Axis& axis = is_horizontal ? horizontal : vertical;
    const double step = tick_step(axis.hi - axis.lo, is_horizontal ? 8 : 6);
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step))));
    for (double tick = std::ceil(axis.lo / step) * step; tick <= axis.hi + 1e-9 * step; tick += step) {
      const int p = axis.to_pixel(tick);
      const std::string label = format_number(tick, decimals);
      if (is_horizontal) {
        cv::line(canvas, {p, frame.y}, {p, frame.y + frame.height}, kGridGrey, 1);
        put_text(canvas, label, {p - 4 * static_cast<int>(label.size()), frame.y + frame.height + 18});
      } else {
        cv::line(canvas, {frame.x, p}, {frame.x + frame.width, p}, kGridGrey, 1);
        put_text(canvas, label, {frame.x - 10 - 8 * static_cast<int>(label.size()), p + 5});
      }
    }
  }
  cv::rectangle(canvas, frame, kBlack, 1);
  put_text(canvas, horizontal_label, {frame.x + frame.width / 2 - 20, frame.y + frame.height + 40});
  put_text(canvas, title, {frame.x, frame.y - 12});
}

// Colours of a 256-entry colour map, from low to high error.
std::vector<cv::Vec3b> colour_map() {
  cv::Mat ramp(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(i) = static_cast<unsigned char>(i);
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
  return {colours.begin<cv::Vec3b>(), colours.end<cv::Vec3b>()};
}

struct ErrorColours {
  std::vector<cv::Vec3b> map = colour_map();
  double min = 0.0;
  double max = 0.0;

  cv::Scalar operator()(double error) const {
    const double unit = max > min ? (error - min) / (max - min) : 0.0;
    const cv::Vec3b c = map[static_cast<std::size_t>(std::clamp(std::lround(unit * 255.0), 0L, 255L))];
    return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
  }
};

void draw_colour_bar(cv::Mat& canvas, const ErrorColours& colours, cv::Rect bar) {
  for (int y = 0; y < bar.height; ++y) {
    const double error = colours.max - (colours.max - colours.min) * y / std::max(1, bar.height - 1);
    cv::line(canvas, {bar.x, bar.y + y}, {bar.x + bar.width, bar.y + y}, colours(error), 1);
  }
  cv::rectangle(canvas, bar, kBlack, 1);
  constexpr int kLabels = 5;
  const double label_step = (colours.max - colours.min) / (kLabels - 1);
  const int decimals = std::max(3, 1 - static_cast<int>(std::floor(std::log10(label_step))));
  for (int i = 0; i < kLabels; ++i) {
    const double fraction = static_cast<double>(i) / (kLabels - 1);
    const int y = bar.y + static_cast<int>(std::lround((1.0 - fraction) * (bar.height - 1)));
    cv::line(canvas, {bar.x + bar.width, y}, {bar.x + bar.width + 4, y}, kBlack, 1);
    put_text(canvas, format_number(colours.min + fraction * (colours.max - colours.min), decimals),
             {bar.x + bar.width + 8, y + 5});
  }
  put_text(canvas, "ATE [m]", {bar.x - 10, bar.y - 12});
}

// The two axes along which the ground truth extends most, in x, y, z order.
std::array<int, 2> widest_axes(const eval::Trajectory& ground_truth) {
  Eigen::Vector3d lo = ground_truth.front().position, hi = lo;
  for (const eval::StampedPose& pose : ground_truth) {
    lo = lo.cwiseMin(pose.position);
    hi = hi.cwiseMax(pose.position);
  }
  const Eigen::Vector3d extent = hi - lo;
  int narrowest = 0;
  extent.minCoeff(&narrowest);
  return narrowest == 0 ? std::array{1, 2} : narrowest == 1 ? std::array{0, 2} : std::array{0, 1};
}

// Equal metres per pixel on both axes, so that the view keeps the trajectory's shape.
std::array<Axis, 2> top_view_axes(const std::vector<cv::Point2d>& points, cv::Rect area) {
  cv::Point2d lo = points.front(), hi = lo;
  for (const cv::Point2d& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double metres_per_pixel =
      1.1 * std::max({(hi.x - lo.x) / area.width, (hi.y - lo.y) / area.height, 1e-6});
  const cv::Point2d centre = 0.5 * (lo + hi);
  const double half_width = 0.5 * metres_per_pixel * area.width;
  const double half_height = 0.5 * metres_per_pixel * area.height;
  return {Axis{centre.x - half_width, centre.x + half_width, area.x, area.x + area.width},
          Axis{centre.y - half_height, centre.y + half_height, area.y + area.height, area.y}};
}

}  // namespace

void plot_trajectory_errors(const std::string& path, const eval::Trajectory& ground_truth,
                            const eval::Trajectory& estimate, const eval::Evaluation& evaluation) {
  cv::Mat canvas(kPanelGap + kTopViewHeight + kPanelGap + kTimelineHeight + kPanelGap, kWidth, CV_8UC3, kWhite);
  const std::array<int, 2> view = widest_axes(ground_truth);
  const auto project = [&](const Eigen::Vector3d& p) { return cv::Point2d(p(view[0]), p(view[1])); };

  std::vector<cv::Point2d> truth_points, estimate_points;
  for (const eval::StampedPose& pose : ground_truth) truth_points.push_back(project(pose.position));
  for (const eval::StampPair& pair : evaluation.pairs) {
    estimate_points.push_back(project(evaluation.sim3.alignment.apply(estimate[pair.second].position)));
  }
  std::vector<cv::Point2d> all_points = truth_points;
  all_points.insert(all_points.end(), estimate_points.begin(), estimate_points.end());

  const cv::Rect top_area(kMarginLeft, kPanelGap, kWidth - kMarginLeft - kMarginRight, kTopViewHeight);
  // Named references rather than a structured binding: C++20 lets a lambda capture one, but clang does
  // only from version 16.
  const std::array<Axis, 2> axes = top_view_axes(all_points, top_area);
  const Axis& across = axes[0];
  const Axis& up = axes[1];
  const char* axis_names[] = {"x", "y", "z"};
  const std::string across_name = std::string(axis_names[view[0]]) + " [m]";
  draw_axes(canvas, across, up, across_name,
            "top view, " + std::string(axis_names[view[1]]) + " [m] over " + across_name +
                ": ground truth (grey), Sim(3)-aligned estimate (coloured by error)");
  const auto to_pixel = [&](const cv::Point2d& p) { return cv::Point(across.to_pixel(p.x), up.to_pixel(p.y)); };
  for (std::size_t k = 1; k < truth_points.size(); ++k) {
    cv::line(canvas, to_pixel(truth_points[k - 1]), to_pixel(truth_points[k]), kGroundTruthGrey, 2, cv::LINE_AA);
  }
  const std::vector<double>& errors = evaluation.sim3.errors;
  const eval::AteStatistics& statistics = evaluation.sim3.statistics;
  const ErrorColours colours{.min = statistics.min,
                             .max = std::max(statistics.max, statistics.min + kSmallestColourRange)};
  for (std::size_t k = 1; k < estimate_points.size(); ++k) {
    cv::line(canvas, to_pixel(estimate_points[k - 1]), to_pixel(estimate_points[k]),
             colours(0.5 * (errors[k - 1] + errors[k])), 2, cv::LINE_AA);
  }
  for (std::size_t k = 0; k < estimate_points.size(); ++k) {
    cv::circle(canvas, to_pixel(estimate_points[k]), 2, colours(errors[k]), cv::FILLED, cv::LINE_AA);
  }
  draw_colour_bar(canvas, colours, cv::Rect(kWidth - kMarginRight + 30, kPanelGap + 20, 20, kTopViewHeight / 2));

  const double first_stamp = estimate[evaluation.pairs.front().second].stamp;
  const double duration = std::max(estimate[evaluation.pairs.back().second].stamp - first_stamp, 1e-3);
  const int timeline_top = 2 * kPanelGap + kTopViewHeight;
  const Axis time{0.0, duration, kMarginLeft, kWidth - kMarginRight};
  const Axis error_axis{0.0, std::max(1.1 * statistics.max, kSmallestErrorAxis), timeline_top + kTimelineHeight,
                        timeline_top};
  draw_axes(canvas, time, error_axis, "time [s]", "Sim(3) ATE [m] over time");
  std::vector<cv::Point> error_line;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    error_line.emplace_back(time.to_pixel(estimate[evaluation.pairs[k].second].stamp - first_stamp),
                            error_axis.to_pixel(errors[k]));
  }
  cv::polylines(canvas, error_line, false, kErrorLineBlue, 1, cv::LINE_AA);
  const int rmse_y = error_axis.to_pixel(statistics.rmse);
  cv::line(canvas, {time.first_pixel, rmse_y}, {time.last_pixel, rmse_y}, kRmseRed, 1, cv::LINE_AA);
  put_text(canvas, "rmse " + format_number(statistics.rmse, 4) + " m",
           {time.last_pixel + 8, rmse_y + 5}, kRmseRed);

  io::write_image(path, canvas);
}

}  // namespace kazeslam::cli
