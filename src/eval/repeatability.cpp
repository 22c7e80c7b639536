#include "kazeslam/eval/repeatability.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace kazeslam::eval {

namespace {

constexpr double kPi = std::numbers::pi;

double cross(const cv::Vec2d& a, const cv::Vec2d& b) { return a[0] * b[1] - a[1] * b[0]; }

double determinant(const cv::Matx22d& m) { return m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0); }

// The largest singular value of a 2x2 matrix: the longest semi-axis of the ellipse it shapes.
double largest_singular_value(const cv::Matx22d& m) {
  const double frobenius2 = m(0, 0) * m(0, 0) + m(0, 1) * m(0, 1) + m(1, 0) * m(1, 0) + m(1, 1) * m(1, 1);
  const double det = determinant(m);
  return std::sqrt(0.5 * (frobenius2 + std::sqrt(std::max(0.0, frobenius2 * frobenius2 - 4.0 * det * det))));
}

bool is_finite(const cv::Matx22d& m) {
  return std::all_of(m.val, m.val + 4, [](double v) { return std::isfinite(v); });
}

// Area of the intersection of two discs of radii r1, r2 whose centres are `distance` apart.
double disc_intersection_area(double r1, double r2, double distance) {
  if (distance >= r1 + r2) return 0.0;
  if (distance <= std::abs(r1 - r2)) return kPi * std::min(r1, r2) * std::min(r1, r2);
  const double d2 = distance * distance;
  const double angle1 = std::acos(std::clamp((d2 + r1 * r1 - r2 * r2) / (2.0 * distance * r1), -1.0, 1.0));
  const double angle2 = std::acos(std::clamp((d2 + r2 * r2 - r1 * r1) / (2.0 * distance * r2), -1.0, 1.0));
  const double kite = std::sqrt(std::max(
      0.0, (-distance + r1 + r2) * (distance + r1 - r2) * (distance - r1 + r2) * (distance + r1 + r2)));
  return r1 * r1 * angle1 + r2 * r2 * angle2 - 0.5 * kite;
}

// Area of the unit disc D intersected with the ellipse E = {c + M u(phi)}, u(phi) = (cos phi, sin phi),
// det M > 0 (so that u runs counter-clockwise on both boundaries).
//
// Method (exact up to root refinement): by Green's theorem the area of D ∩ E is 1/2 ∮ p × dp along its
// boundary, which consists of the arcs of E inside D and the arcs of D inside E. Both integrals are closed
// form: 1/2 Δθ for an arc of the unit circle, 1/2 (det M Δphi + c × M (u(phi_b) - u(phi_a))) for an arc of E.
// The crossings are the roots of g(phi) = |c + M u(phi)|^2 - 1, a trigonometric polynomial of degree 2 (at
// most 4 roots), refined by safeguarded Newton to ~1e-14 rad. They are bracketed by sampling g at
// kCoarseSamples angles and bisecting every interval that a curvature bound cannot prove free of roots, down
// to kFinestInterval. What can escape is a pair of crossings inside one finest interval, where |g| is below
// bound * kFinestInterval^2 / 8: a near-tangency whose sliver has an area below
// bound * (longest semi-axis) * kFinestInterval^3 / 16, of order 1e-9 of the disc for shapes within a few
// times its size. The tests check the overlap error against closed forms to 1e-9 and against a dense grid.
constexpr int kCoarseSamples = 32;
constexpr double kFinestInterval = 2.0 * kPi / 4096;

// cos and sin of the coarse sample angles 2πi/kCoarseSamples, i = 0 .. kCoarseSamples (the last closes the loop).
const std::vector<cv::Vec2d>& coarse_directions() {
  static const std::vector<cv::Vec2d> directions = [] {
    std::vector<cv::Vec2d> table(kCoarseSamples + 1);
    for (int i = 0; i < kCoarseSamples; ++i) {
      const double phi = 2.0 * kPi * i / kCoarseSamples;
      table[static_cast<std::size_t>(i)] = {std::cos(phi), std::sin(phi)};
    }
    table[kCoarseSamples] = table[0];
    return table;
  }();
  return directions;
}

struct Crossing {
  double phi;        // parameter on E
  cv::Vec2d u;       // (cos phi, sin phi)
  double theta;      // angle on the unit circle
  bool enters_disc;  // E's boundary goes from outside D to inside D here
};

class UnitCircleCrossings {
 public:
  UnitCircleCrossings(const cv::Vec2d& c, const cv::Matx22d& m) : c_(c), m_(m) {
    const cv::Vec2d m1(m(0, 0), m(1, 0));
    const cv::Vec2d m2(m(0, 1), m(1, 1));
    constant_ = c.dot(c) + 0.5 * (m1.dot(m1) + m2.dot(m2)) - 1.0;
    cos1_ = 2.0 * c.dot(m1);
    sin1_ = 2.0 * c.dot(m2);
    cos2_ = 0.5 * (m1.dot(m1) - m2.dot(m2));
    sin2_ = m1.dot(m2);
    // |g''| <= amplitude of the first harmonic + 4 * amplitude of the second
    curvature_bound_ = std::hypot(cos1_, sin1_) + 4.0 * std::hypot(cos2_, sin2_);
  }

  // g at the angle whose cosine and sine are given; g >= 0 where E's boundary lies outside the unit disc.
  double value(const cv::Vec2d& direction) const {
    const double c = direction[0];
    const double s = direction[1];
    return constant_ + cos1_ * c + sin1_ * s + cos2_ * (c * c - s * s) + sin2_ * 2.0 * c * s;
  }

  // The crossings in order of increasing phi in [0, 2π).
  std::vector<Crossing> all() const {
    std::vector<Crossing> crossings;
    const std::vector<cv::Vec2d>& directions = coarse_directions();
    const double step = 2.0 * kPi / kCoarseSamples;
    double previous = value(directions[0]);
    for (int i = 1; i <= kCoarseSamples; ++i) {
      const double current = value(directions[static_cast<std::size_t>(i)]);
      scan((i - 1) * step, i * step, previous, current, crossings);
      previous = current;
    }
    return crossings;
  }

 private:
  double slope(const cv::Vec2d& direction) const {
    const double c = direction[0];
    const double s = direction[1];
    return -cos1_ * s + sin1_ * c - 4.0 * cos2_ * c * s + 2.0 * sin2_ * (c * c - s * s);
  }

  void scan(double lo, double hi, double g_lo, double g_hi, std::vector<Crossing>& crossings) const {
    const bool outside_at_lo = g_lo >= 0.0;
    if (outside_at_lo != (g_hi >= 0.0)) {
      crossings.push_back(crossing(root(lo, hi, !outside_at_lo), outside_at_lo));
      return;
    }
    // Below the chord by at most bound * h^2 / 8: no root when both ends are further from zero than that.
    const double width = hi - lo;
    if (std::min(std::abs(g_lo), std::abs(g_hi)) > curvature_bound_ * width * width / 8.0) return;
    if (width <= kFinestInterval) return;
    const double mid = 0.5 * (lo + hi);
    const double g_mid = value(cv::Vec2d(std::cos(mid), std::sin(mid)));
    scan(lo, mid, g_lo, g_mid, crossings);
    scan(mid, hi, g_mid, g_hi, crossings);
  }

  // The root of g in [lo, hi], where g changes sign (rising: from negative to positive): Newton steps,
  // replaced by bisection whenever they would leave the bracket.
  double root(double lo, double hi, bool rising) const {
    double phi = 0.5 * (lo + hi);
    for (int iteration = 0; iteration < 64; ++iteration) {
      const cv::Vec2d direction(std::cos(phi), std::sin(phi));
      const double g = value(direction);
      if (g == 0.0) return phi;
      if ((g < 0.0) == rising) lo = phi; else hi = phi;
      const double newton = phi - g / slope(direction);  // a zero slope gives inf or NaN, rejected below
      const double next = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
      if (std::abs(next - phi) < 1e-14 || hi - lo < 1e-14) return next;
      phi = next;
    }
    return phi;
  }

  Crossing crossing(double phi, bool enters_disc) const {
    const cv::Vec2d u(std::cos(phi), std::sin(phi));
    const cv::Vec2d point = c_ + m_ * u;
    return {phi, u, std::atan2(point[1], point[0]), enters_disc};
  }

  cv::Vec2d c_;
  cv::Matx22d m_;
  double constant_, cos1_, sin1_, cos2_, sin2_, curvature_bound_;
};

double unit_disc_ellipse_intersection_area(const cv::Vec2d& c, const cv::Matx22d& m) {
  const double ellipse_area = kPi * determinant(m);
  if (std::sqrt(c.dot(c)) >= 1.0 + largest_singular_value(m)) return 0.0;

  const UnitCircleCrossings g(c, m);
  std::vector<Crossing> crossings = g.all();
  if (crossings.empty()) {
    if (g.value(cv::Vec2d(1.0, 0.0)) < 0.0) return ellipse_area;  // E's boundary lies inside D, so E does
    const cv::Vec2d origin_in_unit_frame = m.inv() * (-c);
    return origin_in_unit_frame.dot(origin_in_unit_frame) < 1.0 ? kPi : 0.0;  // D inside E, or disjoint
  }

  // Along the counter-clockwise boundary of D ∩ E, an arc of E starts where E enters D and an arc of D
  // starts where E leaves D.
  double twice_area = 0.0;
  const std::size_t count = crossings.size();
  for (std::size_t k = 0; k < count; ++k) {
    if (!crossings[k].enters_disc) continue;
    const Crossing& next = crossings[(k + 1) % count];
    const double phi_b = k + 1 < count ? next.phi : next.phi + 2.0 * kPi;
    twice_area += determinant(m) * (phi_b - crossings[k].phi) + cross(c, m * (next.u - crossings[k].u));
  }
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) { return a.theta < b.theta; });
  for (std::size_t k = 0; k < count; ++k) {
    if (crossings[k].enters_disc) continue;
    const double theta_b = k + 1 < count ? crossings[k + 1].theta : crossings[0].theta + 2.0 * kPi;
    twice_area += theta_b - crossings[k].theta;
  }
  return std::clamp(0.5 * twice_area, 0.0, std::min(kPi, ellipse_area));
}

// Overlap error of the unit disc and the ellipse {c + M u}; M may have either orientation.
double unit_disc_overlap_error(const cv::Vec2d& c, cv::Matx22d m) {
  if (determinant(m) < 0.0) {  // same region, counter-clockwise parametrisation
    m(0, 1) = -m(0, 1);
    m(1, 1) = -m(1, 1);
  }
  const double intersection = unit_disc_ellipse_intersection_area(c, m);
  const double union_area = kPi + kPi * determinant(m) - intersection;
  return 1.0 - intersection / union_area;
}

[[noreturn]] void throw_bad_file(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error("homography file " + path.string() + ": " + what);
}

bool is_singular(const cv::Matx33d& h) {
  cv::Vec3d singular_values;
  cv::SVD::compute(h, singular_values, cv::SVD::NO_UV);
  return !(singular_values[2] > 1e-12 * singular_values[0]);
}

// The region of a keypoint seen through a homography, linearised at the keypoint's centre. Empty when the
// centre maps to or beyond the line at infinity (the point is not in front of the other camera).
std::optional<Ellipse> map_circle(const cv::Matx33d& h, cv::Point2d centre, double radius) {
  const cv::Vec3d q = h * cv::Vec3d(centre.x, centre.y, 1.0);
  if (!(q[2] > 0.0)) return std::nullopt;
  const double x = q[0] / q[2];
  const double y = q[1] / q[2];
  const cv::Matx22d jacobian((h(0, 0) - x * h(2, 0)) / q[2], (h(0, 1) - x * h(2, 1)) / q[2],
                             (h(1, 0) - y * h(2, 0)) / q[2], (h(1, 1) - y * h(2, 1)) / q[2]);
  return Ellipse{{x, y}, jacobian * radius};
}

// Whether the ellipse's bounding box lies within the pixel centres of an image.
bool inside_image(const Ellipse& region, cv::Size size) {
  const double half_width = std::hypot(region.shape(0, 0), region.shape(0, 1));
  const double half_height = std::hypot(region.shape(1, 0), region.shape(1, 1));
  return region.centre.x - half_width >= 0.0 && region.centre.x + half_width <= size.width - 1.0 &&
         region.centre.y - half_height >= 0.0 && region.centre.y + half_height <= size.height - 1.0;
}

// The homography scaled by ±1 so that the centre of the source image maps in front of the camera (w > 0);
// a homography is defined up to scale, and the visibility test needs the sign fixed.
cv::Matx33d oriented(const cv::Matx33d& h, cv::Size source) {
  const cv::Vec3d q = h * cv::Vec3d(0.5 * (source.width - 1), 0.5 * (source.height - 1), 1.0);
  return q[2] < 0.0 ? h * -1.0 : h;
}

void validate_keypoints(const std::vector<cv::KeyPoint>& keypoints, const char* which) {
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& kp = keypoints[i];
    if (!std::isfinite(kp.pt.x) || !std::isfinite(kp.pt.y) || !std::isfinite(kp.size) || !(kp.size > 0.0f)) {
      std::ostringstream message;
      message << "repeatability: " << which << "[" << i << "] has position (" << kp.pt.x << ", " << kp.pt.y
              << ") and size " << kp.size << "; need a finite position and a positive size";
      throw std::invalid_argument(message.str());
    }
  }
}

void validate_inputs(const cv::Matx33d& h, cv::Size size1, cv::Size size2, const RepeatabilityOptions& options) {
  if (!std::all_of(h.val, h.val + 9, [](double v) { return std::isfinite(v); }))
    throw std::invalid_argument("repeatability: the homography has a non-finite entry");
  if (is_singular(h)) throw std::invalid_argument("repeatability: the homography is singular");
  if (size1.width <= 0 || size1.height <= 0 || size2.width <= 0 || size2.height <= 0)
    throw std::invalid_argument("repeatability: image sizes must be positive");
  if (!(options.max_overlap_error > 0.0 && options.max_overlap_error <= 0.5))
    throw std::invalid_argument("repeatability: max_overlap_error must be in (0, 0.5]");
  if (!(options.normalised_radius > 0.0 && std::isfinite(options.normalised_radius)))
    throw std::invalid_argument("repeatability: normalised_radius must be positive");
}

// A keypoint of image 1 that lies in the common part: its circle in image 1.
struct ReferenceRegion {
  cv::Point2d centre;
  double radius;
};

// A keypoint of image 2 that lies in the common part, mapped back into image 1.
struct MappedRegion {
  Ellipse region;
  double area_factor;   // |det shape| = area / π
  double longest_axis;  // largest semi-axis
};

// Uniform grid over image 1 of the mapped regions' centres, for the neighbourhood queries.
class CentreGrid {
 public:
  CentreGrid(const std::vector<MappedRegion>& regions, cv::Size image, double cell)
      : cell_(cell),
        columns_(static_cast<int>(std::ceil(image.width / cell)) + 1),
        rows_(static_cast<int>(std::ceil(image.height / cell)) + 1),
        cell_start_(static_cast<std::size_t>(columns_ * rows_) + 1, 0),
        indices_(regions.size()) {
    std::vector<int> cell_of(regions.size());
    for (std::size_t j = 0; j < regions.size(); ++j) {
      cell_of[j] = cell_index(regions[j].region.centre);
      ++cell_start_[static_cast<std::size_t>(cell_of[j]) + 1];
    }
    for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t j = 0; j < regions.size(); ++j) indices_[fill[cell_of[j]]++] = static_cast<int>(j);
  }

  // Calls visit(j) for the regions in the 3x3 cells around `centre`: all those within one cell size of it.
  template <typename Visit>
  void for_each_near(cv::Point2d centre, Visit visit) const {
    const int cx = column(centre.x);
    const int cy = row(centre.y);
    for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(columns_ - 1, cx + 1); ++x) {
        const int k = y * columns_ + x;
        for (int n = cell_start_[k]; n < cell_start_[k + 1]; ++n) visit(indices_[n]);
      }
    }
  }

 private:
  int column(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, columns_ - 1); }
  int row(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_)), 0, rows_ - 1); }
  int cell_index(cv::Point2d p) const { return row(p.y) * columns_ + column(p.x); }

  double cell_;
  int columns_;
  int rows_;
  std::vector<int> cell_start_;
  std::vector<int> indices_;
};

struct Candidate {
  double error;
  int reference;
  int mapped;
};

}  // namespace

double overlap_error(const Ellipse& a, const Ellipse& b) {
  const double det_a = determinant(a.shape);
  const double det_b = determinant(b.shape);
  const bool finite = std::isfinite(a.centre.x) && std::isfinite(a.centre.y) && std::isfinite(b.centre.x) &&
                      std::isfinite(b.centre.y) && is_finite(a.shape) && is_finite(b.shape);
  if (!finite || det_a == 0.0 || det_b == 0.0)
    throw std::invalid_argument("overlap_error: regions must be finite ellipses with non-zero area");
  // The overlap error is invariant under affine maps; in the frame where `a` is the unit disc it reduces to
  // the disc against one ellipse.
  const cv::Matx22d to_unit_frame = a.shape.inv();
  const cv::Point2d offset = b.centre - a.centre;
  return unit_disc_overlap_error(to_unit_frame * cv::Vec2d(offset.x, offset.y), to_unit_frame * b.shape);
}

cv::Matx33d read_homography(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw_bad_file(path, "not found");
  if (std::filesystem::is_directory(path)) throw_bad_file(path, "is a directory");
  std::ifstream in(path);
  if (!in) throw_bad_file(path, "cannot be opened");
  std::vector<double> numbers;
  std::string token;
  while (in >> token) {
    const char* first = token.data() + (token.front() == '+' ? 1 : 0);
    const char* last = token.data() + token.size();
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error != std::errc() || end != last)
      throw_bad_file(path, "entry " + std::to_string(numbers.size() + 1) + " '" + token + "' is not a valid number");
    if (!std::isfinite(value))
      throw_bad_file(path, "entry " + std::to_string(numbers.size() + 1) + " '" + token + "' is not finite");
    numbers.push_back(value);
  }
  if (in.bad()) throw_bad_file(path, "read error");
  if (numbers.size() != 9)
    throw_bad_file(path, "expected 9 numbers (a 3x3 matrix), found " + std::to_string(numbers.size()));
  cv::Matx33d h;
  std::copy(numbers.begin(), numbers.end(), h.val);
  if (is_singular(h)) throw_bad_file(path, "the matrix is singular");
  return h;
}

// Follows the protocol of the Oxford evaluation code: regions of image 2 are mapped into image 1, both regions
// of a pair are scaled by normalised_radius / (radius of the image-1 region) about their own centres, and the
// overlap error of the scaled pair decides. Necessary conditions, each cheaper than the exact overlap,
// discard most pairs:
//   centre inside: an ellipse is bisected by every line through its centre, so if the centre of the mapped
//     region lay outside the (scaled) image-1 disc, a line through it missing the disc would leave at most half
//     of the mapped region's area in the intersection: IoU <= 1/2. With max_overlap_error <= 0.5 a
//     correspondence therefore has its centres closer than normalised_radius, a tighter bound than the sum of
//     the radii; the grid over image 1 enumerates just those pairs;
//   area ratio: IoU <= smaller area / larger area, so the ratio must exceed 1 - max_overlap_error;
//   disc bound: the intersection is at most that of the image-1 disc with the disc around the other region.
RepeatabilityResult repeatability(const std::vector<cv::KeyPoint>& keypoints1,
                                  const std::vector<cv::KeyPoint>& keypoints2, const cv::Matx33d& homography,
                                  cv::Size size1, cv::Size size2, const RepeatabilityOptions& options) {
  validate_inputs(homography, size1, size2, options);
  validate_keypoints(keypoints1, "keypoints1");
  validate_keypoints(keypoints2, "keypoints2");
  const cv::Matx33d forward = oriented(homography, size1);
  const cv::Matx33d backward = oriented(homography.inv(), size2);

  std::vector<ReferenceRegion> references;
  for (const cv::KeyPoint& kp : keypoints1) {
    const cv::Point2d centre(kp.pt.x, kp.pt.y);
    const double radius = 0.5 * kp.size;
    const std::optional<Ellipse> in_image2 = map_circle(forward, centre, radius);
    if (inside_image({centre, cv::Matx22d::eye() * radius}, size1) && in_image2 && inside_image(*in_image2, size2))
      references.push_back({centre, radius});
  }
  std::vector<MappedRegion> mapped;
  for (const cv::KeyPoint& kp : keypoints2) {
    const cv::Point2d centre(kp.pt.x, kp.pt.y);
    const double radius = 0.5 * kp.size;
    const std::optional<Ellipse> in_image1 = map_circle(backward, centre, radius);
    if (!inside_image({centre, cv::Matx22d::eye() * radius}, size2) || !in_image1 || !inside_image(*in_image1, size1))
      continue;
    mapped.push_back({*in_image1, std::abs(determinant(in_image1->shape)), largest_singular_value(in_image1->shape)});
  }

  RepeatabilityResult result;
  result.n1 = static_cast<int>(references.size());
  result.n2 = static_cast<int>(mapped.size());
  if (references.empty() || mapped.empty()) return result;

  const double radius = options.normalised_radius;
  const double min_overlap = 1.0 - options.max_overlap_error;
  const CentreGrid grid(mapped, size1, radius);

  std::vector<Candidate> candidates;
  const double reference_area = kPi * radius * radius;
  for (std::size_t i = 0; i < references.size(); ++i) {
    const ReferenceRegion& reference = references[i];
    const double scale = radius / reference.radius;
    grid.for_each_near(reference.centre, [&](int j) {
      const MappedRegion& other = mapped[static_cast<std::size_t>(j)];
      const cv::Point2d offset = other.region.centre - reference.centre;
      const double squared_distance = offset.dot(offset);
      if (squared_distance >= radius * radius) return;
      const double area_ratio = other.area_factor / (reference.radius * reference.radius);
      if (std::min(area_ratio, 1.0 / area_ratio) <= min_overlap) return;
      const double distance = std::sqrt(squared_distance);
      const double other_reach = scale * other.longest_axis;
      const double other_area = reference_area * area_ratio;
      const double intersection_bound = disc_intersection_area(radius, other_reach, distance);
      if (intersection_bound / (reference_area + other_area - intersection_bound) <= min_overlap) return;
      // In the frame where the scaled image-1 region is the unit disc: offset / radius, shape scale / radius.
      const double error = unit_disc_overlap_error(cv::Vec2d(offset.x, offset.y) / radius,
                                                   other.region.shape * (1.0 / reference.radius));
      if (error < options.max_overlap_error) candidates.push_back({error, static_cast<int>(i), j});
    });
  }

  // One-to-one: greedily by increasing overlap error, each keypoint used at most once.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.error, a.reference, a.mapped) < std::tie(b.error, b.reference, b.mapped);
  });
  std::vector<bool> reference_used(references.size(), false);
  std::vector<bool> mapped_used(mapped.size(), false);
  for (const Candidate& candidate : candidates) {
    const auto reference = static_cast<std::size_t>(candidate.reference);
    const auto other = static_cast<std::size_t>(candidate.mapped);
    if (reference_used[reference] || mapped_used[other]) continue;
    reference_used[reference] = true;
    mapped_used[other] = true;
    ++result.correspondences;
  }
  result.repeatability = static_cast<double>(result.correspondences) / std::min(result.n1, result.n2);
  return result;
}

}  // namespace kazeslam::eval
