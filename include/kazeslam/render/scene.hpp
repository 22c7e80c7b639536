// The rendered world: an axis-aligned room seen from inside, with axis-aligned furniture boxes in it,
// every face papered with a tiled texture at a physical texel size. Rays are cast analytically
// (slab tests), so depth, occlusion and texture coordinates are exact.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kazeslam/render/texture.hpp"

namespace kazeslam::render {

// How one face is papered. Texture axes: on faces normal to x, u runs along +y and v along -z; normal to
// y, u along +x and v along -z (photographs on walls stand upright when z is up, as in TUM's
// motion-capture frame); normal to z, u along +x and v along +y.
struct FaceMaterial {
  int texture = 0;                                          // index into the scene's textures
  double texel_size_m = 0.003;                              // edge of one full-resolution texel
  Eigen::Vector2d offset_texels = Eigen::Vector2d::Zero();  // texture coordinates of the world origin
  float gain = 1.0f;                                        // brightness factor of the face
};

// Face f of a box is normal to axis f / 2, on the box's minimum side when f is even, maximum when odd.
struct TexturedBox {
  Eigen::AlignedBox3d bounds;
  std::array<FaceMaterial, 6> faces;
};

// A ray from a camera centre, with its differentials: how its direction changes per pixel column / row.
struct WorldRay {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // need not be unit: points are origin + t * direction
  Eigen::Vector3d d_dx;
  Eigen::Vector3d d_dy;
};

struct SurfaceSample {
  float value = 0.0f;  // grey level
  int surface = -1;    // room faces 0..5, face f of furniture box b: 6 + 6 b + f; -1: the ray hit nothing
  double t = 0.0;      // ray parameter of the hit
};

class Scene {
 public:
  // Throws std::invalid_argument for no textures, an empty room, or a face with a texture index out of range
  // or a non-positive texel size.
  Scene(std::vector<Texture> textures, TexturedBox room, std::vector<TexturedBox> furniture);

  const TexturedBox& room() const { return room_; }
  const std::vector<TexturedBox>& furniture() const { return furniture_; }

  // The nearest surface in front of the ray origin and its texture filtered over the pixel footprint the
  // ray differentials span. A furniture box that contains the origin is invisible from it.
  SurfaceSample trace(const WorldRay& ray) const;

 private:
  float shade(const FaceMaterial& material, int axis, const WorldRay& ray, double t) const;

  std::vector<Texture> textures_;
  TexturedBox room_;
  std::vector<TexturedBox> furniture_;
};

struct RoomOptions {
  double margin_m = 1.75;  // room walls this far beyond the camera path
  Eigen::Vector3d minimum_size_m = Eigen::Vector3d(4.0, 4.0, 2.5);
  int furniture_count = 8;           // boxes standing on the floor (z minimum)
  double camera_clearance_m = 0.6;   // no box comes closer than this to the path
  double min_texel_size_m = 0.0025;  // each face draws its texel size in this range:
  double max_texel_size_m = 0.004;   // detail resolved at 1-3 m with f ~ 500 px
};

// A room around the camera positions (their bounding box grown by the margin, at least the minimum size)
// with furniture placed at random but clear of the path, and a random texture, offset, texel size and
// gain per face. The same positions, textures and seed give the same scene. Throws std::invalid_argument
// when there are no positions or no textures.
Scene make_room_scene(const std::vector<Eigen::Vector3d>& camera_positions, std::vector<Texture> textures,
                      std::uint64_t seed, const RoomOptions& options = {});

}  // namespace kazeslam::render
