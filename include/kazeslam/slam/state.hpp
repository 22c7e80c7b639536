// The filter state: one Eigen mean and covariance holding the 13-d camera (r, q, v, w) followed by the
// features, each in inverse depth (x y z theta phi rho) or as a Euclidean point (x y z), and the index that
// maps stable feature ids to their offsets while features are added, removed and re-parametrised. The
// covariance lives in storage with room for more features, so that these changes move only the entries
// whose row or column changes instead of copying the whole matrix (megabytes with a hundred features).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kazeslam/slam/quaternion.hpp"

namespace kazeslam::slam {

// Offsets of the camera blocks in the state; the camera always comes first.
namespace camera_block {
constexpr Eigen::Index position = 0;          // r^W, world frame
constexpr Eigen::Index orientation = 3;       // q^{WC} (w, x, y, z)
constexpr Eigen::Index velocity = 7;          // v^W, length units per tick
constexpr Eigen::Index angular_velocity = 10;  // omega^C, radians per tick, camera frame
constexpr Eigen::Index size = 13;
constexpr Eigen::Index pose_size = 7;  // r and q: the part measurements depend on
}  // namespace camera_block

using CameraVector = Eigen::Matrix<double, camera_block::size, 1>;

enum class FeatureKind {
  InverseDepth,  // anchor x y z (the camera centre at initialisation), azimuth theta, elevation phi, rho
  Xyz,           // world point
};

constexpr Eigen::Index parameter_count(FeatureKind kind) { return kind == FeatureKind::InverseDepth ? 6 : 3; }

using FeatureId = std::uint64_t;

// What map management counts per feature (Civera's predicted / measured counters), in EKF cycles.
struct FeatureCounts {
  int predicted = 0;  // frames in which the feature projected into the image
  int measured = 0;   // frames in which it was an inlier of the update
  std::uint64_t created_cycle = 0;
  std::uint64_t last_measured_cycle = 0;
  bool predicted_in_last_frame = false;
};

struct FeatureSlot {
  FeatureId id = 0;
  FeatureKind kind = FeatureKind::InverseDepth;
  Eigen::Index offset = 0;  // first row of the feature in the state
  FeatureCounts counts;

  Eigen::Index size() const { return parameter_count(kind); }
};

// Ids are never reused and grow with each insertion; slots stay sorted by offset, hence also by id.
class FilterState {
 public:
  // The camera at the origin with identity orientation, at rest, with zero covariance.
  FilterState();

  Eigen::Index dimension() const { return mean_.size(); }
  const Eigen::VectorXd& mean() const { return mean_; }
  Eigen::VectorXd& mean() { return mean_; }
  // dimension() x dimension(), column-major with the storage's leading dimension (outerStride()).
  Eigen::Block<const Eigen::MatrixXd> covariance() const { return covariance_storage_.topLeftCorner(dimension(), dimension()); }
  Eigen::Block<Eigen::MatrixXd> covariance() { return covariance_storage_.topLeftCorner(dimension(), dimension()); }

  Eigen::Vector3d position() const { return mean_.segment<3>(camera_block::position); }
  Quaternion orientation() const { return mean_.segment<4>(camera_block::orientation); }
  Eigen::Vector3d velocity() const { return mean_.segment<3>(camera_block::velocity); }
  Eigen::Vector3d angular_velocity() const { return mean_.segment<3>(camera_block::angular_velocity); }
  CameraVector camera() const { return mean_.head<camera_block::size>(); }

  std::span<const FeatureSlot> features() const { return slots_; }
  std::span<FeatureSlot> features() { return slots_; }
  std::size_t feature_count() const { return slots_.size(); }
  // nullptr for an unknown (e.g. deleted) id; O(log n).
  const FeatureSlot* find(FeatureId id) const;
  FeatureSlot* find(FeatureId id);

  Eigen::VectorXd feature_parameters(const FeatureSlot& slot) const { return mean_.segment(slot.offset, slot.size()); }

  // Appends a feature with mean `parameters`, covariance `cross` (its size x dimension()) with the present
  // state and `own_covariance` with itself; returns its id. Sizes must match the kind.
  FeatureId add_feature(FeatureKind kind, const Eigen::VectorXd& parameters, const Eigen::MatrixXd& cross,
                        const Eigen::MatrixXd& own_covariance, std::uint64_t cycle);

  struct FeatureBlocks {
    Eigen::VectorXd parameters;
    Eigen::MatrixXd cross;
    Eigen::MatrixXd own_covariance;
  };
  // Appends `count` features of `kind` with at most one growth of the covariance's storage (which copies
  // the whole covariance) instead of one per feature: blocks(i, covariance) gives the i-th feature's
  // blocks as add_feature takes them, from the covariance of the state as it is when that feature is
  // appended (the features appended before it included), so the result is that of `count` add_feature
  // calls. Returns the ids.
  using FeatureBlocksOf = std::function<FeatureBlocks(std::size_t, const Eigen::Ref<const Eigen::MatrixXd>&)>;
  std::vector<FeatureId> add_features(FeatureKind kind, std::size_t count, std::uint64_t cycle,
                                      const FeatureBlocksOf& blocks);

  // Removes the rows and columns of the features with these ids (unknown ids are ignored), in one pass.
  void remove_features(std::span<const FeatureId> ids);
  void remove_all_features();

  // Replaces a feature's parameters by `parameters` of `kind` whose Jacobian with respect to the old
  // parameters is `jacobian` (new size x old size): P <- J P J^T with J the identity elsewhere. Keeps id and
  // counts. The new kind may not have more parameters than the old (inverse depth -> XYZ is the conversion
  // map management makes); std::invalid_argument otherwise.
  void reparametrise_feature(FeatureId id, FeatureKind kind, const Eigen::VectorXd& parameters,
                             const Eigen::MatrixXd& jacobian);

 private:
  struct KeptRun {  // state indices [from, from + length) that stay, in order
    Eigen::Index from, length;
  };
  // Moves the kept runs' entries to the front of the mean and of the covariance's rows and columns.
  void keep_only(std::span<const KeptRun> kept);
  void reserve(Eigen::Index dimension);

  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_storage_;  // at least dimension() x dimension(); the rest is unused
  std::vector<FeatureSlot> slots_;
  FeatureId next_id_ = 1;
};

// Copies the lower triangle onto the upper one, so that the matrix is exactly symmetric.
void mirror_lower_triangle(Eigen::Ref<Eigen::MatrixXd> matrix);

struct CovarianceHealth {
  bool finite = true;
  bool symmetric = true;
  bool positive_semidefinite = true;  // only examined by the full check
  bool ok() const { return finite && symmetric && positive_semidefinite; }
};

// The cheap check (O(n^2): finite entries on and below the diagonal, non-negative diagonal) and, with
// `full`, finite entries above it, exact symmetry and a PSD test (O(n^3)/3: Cholesky of
// P + 1e-9 max(diag P) I, i.e. no eigenvalue below -1e-9 max(diag P)).
CovarianceHealth check_covariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance, bool full);

// The minimal repair of a symmetric matrix that is not PSD: symmetrise, then set its negative eigenvalues
// to zero, which gives the nearest PSD matrix in the Frobenius norm (Higham 1988). Non-finite entries
// cannot be repaired: returns false and leaves the matrix unchanged then.
bool repair_covariance(Eigen::Ref<Eigen::MatrixXd> covariance);

}  // namespace kazeslam::slam
