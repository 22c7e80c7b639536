#include "kazeslam/render/scene.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "random.hpp"

namespace kazeslam::render {

namespace {

constexpr int kFacesPerBox = 6;

// World components along which u and v run on a face normal to each axis, and the sign of v (see
// FaceMaterial).
struct FaceAxes {
  int u;
  int v;
  double v_sign;
};
constexpr std::array<FaceAxes, 3> kFaceAxes = {{{1, 2, -1.0}, {0, 2, -1.0}, {0, 1, 1.0}}};

void validate_box(const TexturedBox& box, std::size_t texture_count, const std::string& name) {
  if (box.bounds.isEmpty() || (box.bounds.sizes().array() <= 0.0).any()) {
    throw std::invalid_argument(name + " has an empty or flat box");
  }
  for (const FaceMaterial& face : box.faces) {
    if (face.texture < 0 || static_cast<std::size_t>(face.texture) >= texture_count) {
      throw std::invalid_argument(name + " uses texture " + std::to_string(face.texture) + " of " +
                                  std::to_string(texture_count));
    }
    if (!(face.texel_size_m > 0.0)) throw std::invalid_argument(name + " has a face with a non-positive texel size");
  }
}

FaceMaterial random_material(detail::Random& random, const std::vector<Texture>& textures, const RoomOptions& options) {
  FaceMaterial material;
  material.texture = random.index(static_cast<int>(textures.size()));
  material.texel_size_m = random.uniform(options.min_texel_size_m, options.max_texel_size_m);
  const Texture& texture = textures[static_cast<std::size_t>(material.texture)];
  // One mirrored period is two images wide.
  material.offset_texels = {random.uniform(0.0, 2.0 * texture.width()), random.uniform(0.0, 2.0 * texture.height())};
  material.gain = static_cast<float>(random.uniform(0.55, 1.0));
  return material;
}

TexturedBox random_box(detail::Random& random, const std::vector<Texture>& textures, const RoomOptions& options,
                       const Eigen::AlignedBox3d& bounds) {
  TexturedBox box{bounds, {}};
  for (FaceMaterial& face : box.faces) face = random_material(random, textures, options);
  return box;
}

bool clear_of_path(const Eigen::AlignedBox3d& box, const std::vector<Eigen::Vector3d>& positions, double clearance) {
  return std::all_of(positions.begin(), positions.end(),
                     [&](const Eigen::Vector3d& p) { return box.exteriorDistance(p) >= clearance; });
}

}  // namespace

Scene::Scene(std::vector<Texture> textures, TexturedBox room, std::vector<TexturedBox> furniture)
    : textures_(std::move(textures)), room_(std::move(room)), furniture_(std::move(furniture)) {
  if (textures_.empty()) throw std::invalid_argument("a scene needs at least one texture");
  validate_box(room_, textures_.size(), "the room");
  for (std::size_t i = 0; i < furniture_.size(); ++i) {
    validate_box(furniture_[i], textures_.size(), "furniture box " + std::to_string(i));
  }
}

float Scene::shade(const FaceMaterial& material, int axis, const WorldRay& ray, double t) const {
  const Eigen::Vector3d point = ray.origin + t * ray.direction;
  // How the hit point moves on the face plane per pixel: t' d + t d' with t' from staying on the plane.
  const double along_normal = ray.direction[axis];
  const Eigen::Vector3d dp_dx = t * (ray.d_dx - (ray.d_dx[axis] / along_normal) * ray.direction);
  const Eigen::Vector3d dp_dy = t * (ray.d_dy - (ray.d_dy[axis] / along_normal) * ray.direction);
  const FaceAxes& axes = kFaceAxes[static_cast<std::size_t>(axis)];
  const double scale = 1.0 / material.texel_size_m;
  const auto to_texels = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector2d(v[axes.u] * scale, axes.v_sign * v[axes.v] * scale);
  };
  const Texture& texture = textures_[static_cast<std::size_t>(material.texture)];
  return material.gain * texture.sample(to_texels(point) + material.offset_texels, to_texels(dp_dx), to_texels(dp_dy));
}

SurfaceSample Scene::trace(const WorldRay& ray) const {
  // 1 / direction is +-inf along a zero component, which the slab comparisons below handle.
  const Eigen::Vector3d inverse = ray.direction.cwiseInverse();

  // Inside the room the ray leaves through the nearest of the three planes it heads towards.
  double best_t = std::numeric_limits<double>::infinity();
  int best_axis = -1;
  int best_surface = -1;
  const FaceMaterial* best_material = nullptr;
  for (int axis = 0; axis < 3; ++axis) {
    const bool towards_max = inverse[axis] > 0.0;
    const double plane = towards_max ? room_.bounds.max()[axis] : room_.bounds.min()[axis];
    const double t = (plane - ray.origin[axis]) * inverse[axis];
    if (t > 0.0 && t < best_t) {
      best_t = t;
      best_axis = axis;
      best_surface = 2 * axis + (towards_max ? 1 : 0);
    }
  }
  if (best_surface >= 0) best_material = &room_.faces[static_cast<std::size_t>(best_surface)];

  for (std::size_t box_index = 0; box_index < furniture_.size(); ++box_index) {
    const TexturedBox& box = furniture_[box_index];
    double t_enter = -std::numeric_limits<double>::infinity();
    double t_exit = std::numeric_limits<double>::infinity();
    int enter_axis = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double t_min_side = (box.bounds.min()[axis] - ray.origin[axis]) * inverse[axis];
      const double t_max_side = (box.bounds.max()[axis] - ray.origin[axis]) * inverse[axis];
      const double t_near = std::min(t_min_side, t_max_side);
      if (t_near > t_enter) {
        t_enter = t_near;
        enter_axis = axis;
      }
      t_exit = std::min(t_exit, std::max(t_min_side, t_max_side));
    }
    if (t_enter > 0.0 && t_enter <= t_exit && t_enter < best_t) {
      best_t = t_enter;
      best_axis = enter_axis;
      // Moving towards +axis, the ray enters through the minimum side.
      const int face = 2 * enter_axis + (inverse[enter_axis] > 0.0 ? 0 : 1);
      best_surface = kFacesPerBox * (1 + static_cast<int>(box_index)) + face;
      best_material = &box.faces[static_cast<std::size_t>(face)];
    }
  }
  if (best_material == nullptr) return {};
  return {shade(*best_material, best_axis, ray, best_t), best_surface, best_t};
}

Scene make_room_scene(const std::vector<Eigen::Vector3d>& camera_positions, std::vector<Texture> textures,
                      std::uint64_t seed, const RoomOptions& options) {
  if (camera_positions.empty()) throw std::invalid_argument("a room needs at least one camera position");
  if (textures.empty()) throw std::invalid_argument("a room needs at least one texture");
  Eigen::AlignedBox3d room_bounds;
  for (const Eigen::Vector3d& p : camera_positions) room_bounds.extend(p);
  room_bounds.min().array() -= options.margin_m;
  room_bounds.max().array() += options.margin_m;
  const Eigen::Vector3d growth = (options.minimum_size_m - room_bounds.sizes()).cwiseMax(0.0) / 2.0;
  room_bounds.min() -= growth;
  room_bounds.max() += growth;

  detail::Random random(detail::hash_combine(seed, 0x726f6f6dULL));
  TexturedBox room = random_box(random, textures, options, room_bounds);

  // Boxes stand on the floor, clear of the path and of each other; a box that finds no free place after
  // a bounded number of draws is left out, so crowded paths get fewer boxes.
  constexpr int kDrawsPerBox = 200;
  std::vector<TexturedBox> furniture;
  const Eigen::Vector3d room_size = room_bounds.sizes();
  for (int box_index = 0; box_index < options.furniture_count; ++box_index) {
    for (int draw = 0; draw < kDrawsPerBox; ++draw) {
      const Eigen::Vector3d size(random.uniform(0.4, std::min(1.4, room_size.x() / 3.0)),
                                 random.uniform(0.4, std::min(1.4, room_size.y() / 3.0)),
                                 random.uniform(0.4, std::min(2.0, room_size.z() - 0.3)));
      const Eigen::Vector3d corner(random.uniform(room_bounds.min().x(), room_bounds.max().x() - size.x()),
                                   random.uniform(room_bounds.min().y(), room_bounds.max().y() - size.y()),
                                   room_bounds.min().z());
      const Eigen::AlignedBox3d bounds(corner, corner + size);
      const bool overlaps = std::any_of(furniture.begin(), furniture.end(),
                                        [&](const TexturedBox& other) { return other.bounds.intersects(bounds); });
      if (overlaps || !clear_of_path(bounds, camera_positions, options.camera_clearance_m)) continue;
      furniture.push_back(random_box(random, textures, options, bounds));
      break;
    }
  }
  return Scene(std::move(textures), std::move(room), std::move(furniture));
}

}  // namespace kazeslam::render
