// The state container: feature insertion, removal and re-parametrisation as moves of the mean's and the
// covariance's entries within their storage, and the covariance checks and repair.
#include "kazeslam/slam/state.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "slam/covariance_kernels.hpp"

namespace kazeslam::slam {

FilterState::FilterState()
    : mean_(CameraVector::Zero()), covariance_storage_(Eigen::MatrixXd::Zero(camera_block::size, camera_block::size)) {
  mean_[camera_block::orientation] = 1.0;
}

const FeatureSlot* FilterState::find(FeatureId id) const {
  const auto it = std::lower_bound(slots_.begin(), slots_.end(), id,
                                   [](const FeatureSlot& slot, FeatureId key) { return slot.id < key; });
  return it != slots_.end() && it->id == id ? &*it : nullptr;
}

FeatureSlot* FilterState::find(FeatureId id) {
  return const_cast<FeatureSlot*>(static_cast<const FilterState&>(*this).find(id));
}

FeatureId FilterState::add_feature(FeatureKind kind, const Eigen::VectorXd& parameters, const Eigen::MatrixXd& cross,
                                   const Eigen::MatrixXd& own_covariance, std::uint64_t cycle) {
  return add_features(kind, 1, cycle, [&](std::size_t, const Eigen::Ref<const Eigen::MatrixXd>&) {
    return FeatureBlocks{parameters, cross, own_covariance};
  })[0];
}

std::vector<FeatureId> FilterState::add_features(FeatureKind kind, std::size_t count, std::uint64_t cycle,
                                                 const FeatureBlocksOf& blocks) {
  const Eigen::Index size = parameter_count(kind);
  const Eigen::Index old_dimension = dimension();
  const Eigen::Index new_dimension = old_dimension + size * static_cast<Eigen::Index>(count);
  const Eigen::Index capacity = covariance_storage_.rows();
  if (new_dimension > capacity) reserve(std::max(new_dimension, capacity + capacity / 2));
  mean_.conservativeResize(new_dimension);
  Eigen::MatrixXd& p = covariance_storage_;
  std::vector<FeatureId> ids;
  ids.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Index n = old_dimension + size * static_cast<Eigen::Index>(i);
    const FeatureBlocks b = blocks(i, p.topLeftCorner(n, n));
    if (b.parameters.size() != size || b.cross.rows() != size || b.cross.cols() != n ||
        b.own_covariance.rows() != size || b.own_covariance.cols() != size) {
      // Leave the state as it was before this call (the storage beyond it is unused).
      mean_.conservativeResize(old_dimension);
      slots_.resize(slots_.size() - i);
      next_id_ -= i;
      throw std::invalid_argument("FilterState::add_feature: block sizes do not match the feature kind and state");
    }
    mean_.segment(n, size) = b.parameters;
    p.block(n, 0, size, n) = b.cross;
    p.block(0, n, n, size) = b.cross.transpose();
    p.block(n, n, size, size) = b.own_covariance;

    FeatureSlot slot;
    slot.id = next_id_++;
    slot.kind = kind;
    slot.offset = n;
    slot.counts.created_cycle = cycle;
    slot.counts.last_measured_cycle = cycle;
    slots_.push_back(slot);
    ids.push_back(slot.id);
  }
  return ids;
}

void FilterState::reserve(Eigen::Index dimension) {
  if (dimension <= covariance_storage_.rows()) return;
  Eigen::MatrixXd larger(dimension, dimension);
  larger.topLeftCorner(this->dimension(), this->dimension()) = covariance();
  covariance_storage_ = std::move(larger);
}

void FilterState::keep_only(std::span<const KeptRun> kept) {
  // Every entry moves towards the start of its column and every column towards the first, so a forward
  // pass reads each entry before anything overwrites it. Entries that stay where they are (rows and
  // columns before the first removed index) are not touched.
  const auto move_forward = [](const double* first, Eigen::Index length, double* destination) {
    if (destination != first) std::copy(first, first + length, destination);
  };
  Eigen::Index column = 0;
  for (const KeptRun& columns : kept) {
    for (Eigen::Index c = columns.from; c < columns.from + columns.length; ++c, ++column) {
      const double* source = &covariance_storage_(0, c);
      double* destination = &covariance_storage_(0, column);
      for (Eigen::Index row = 0; const KeptRun& rows : kept) {
        move_forward(source + rows.from, rows.length, destination + row);
        row += rows.length;
      }
    }
  }
  for (Eigen::Index index = 0; const KeptRun& run : kept) {
    move_forward(mean_.data() + run.from, run.length, mean_.data() + index);
    index += run.length;
  }
  mean_.conservativeResize(column);
}

void FilterState::remove_features(std::span<const FeatureId> ids) {
  std::vector<FeatureId> doomed(ids.begin(), ids.end());
  std::sort(doomed.begin(), doomed.end());
  std::vector<KeptRun> kept{{0, camera_block::size}};
  std::vector<FeatureSlot> kept_slots;
  kept_slots.reserve(slots_.size());
  Eigen::Index kept_size = camera_block::size;
  for (FeatureSlot slot : slots_) {
    if (std::binary_search(doomed.begin(), doomed.end(), slot.id)) continue;
    if (kept.back().from + kept.back().length == slot.offset) {
      kept.back().length += slot.size();
    } else {
      kept.push_back({slot.offset, slot.size()});
    }
    slot.offset = kept_size;
    kept_size += slot.size();
    kept_slots.push_back(slot);
  }
  if (kept_slots.size() == slots_.size()) return;
  keep_only(kept);
  slots_ = std::move(kept_slots);
}

void FilterState::remove_all_features() {
  mean_.conservativeResize(camera_block::size);
  slots_.clear();
}

void FilterState::reparametrise_feature(FeatureId id, FeatureKind kind, const Eigen::VectorXd& parameters,
                                        const Eigen::MatrixXd& jacobian) {
  FeatureSlot* slot = find(id);
  if (!slot) throw std::invalid_argument("FilterState::reparametrise_feature: unknown feature id");
  const Eigen::Index old_size = slot->size();
  const Eigen::Index new_size = parameter_count(kind);
  if (parameters.size() != new_size || jacobian.rows() != new_size || jacobian.cols() != old_size) {
    throw std::invalid_argument("FilterState::reparametrise_feature: sizes do not match the kinds");
  }
  if (new_size > old_size) {
    throw std::invalid_argument("FilterState::reparametrise_feature: the new kind has more parameters than the old");
  }
  const Eigen::Index n = dimension();
  const Eigen::Index before = slot->offset;
  const Eigen::Index after = n - before - old_size;
  const Eigen::Index old_after_start = before + old_size;
  const Eigen::Index new_after_start = before + new_size;

  // The feature's new rows from the old covariance, before its rows move.
  const auto p = covariance();
  const Eigen::MatrixXd rows_before = jacobian * p.block(before, 0, old_size, before);
  const Eigen::MatrixXd rows_after = jacobian * p.block(before, old_after_start, old_size, after);
  const Eigen::MatrixXd own = jacobian * p.block(before, before, old_size, old_size) * jacobian.transpose();

  const KeptRun kept[] = {{0, new_after_start}, {old_after_start, after}};
  keep_only(kept);
  mean_.segment(before, new_size) = parameters;
  auto q = covariance();
  q.block(before, 0, new_size, before) = rows_before;
  q.block(0, before, before, new_size) = rows_before.transpose();
  q.block(before, new_after_start, new_size, after) = rows_after;
  q.block(new_after_start, before, after, new_size) = rows_after.transpose();
  q.block(before, before, new_size, new_size) = 0.5 * (own + own.transpose());

  slot->kind = kind;
  for (FeatureSlot& later : slots_) {
    if (later.offset > before) later.offset += new_size - old_size;
  }
}

void mirror_lower_triangle(Eigen::Ref<Eigen::MatrixXd> matrix) {
  assert(matrix.rows() == matrix.cols());
  constexpr std::size_t kTile = 32;
  const auto n = static_cast<std::size_t>(matrix.rows());
  for (std::size_t column = 0; column < n; column += kTile) {
    kernels::mirror_lower_columns(matrix.data(), n, static_cast<std::size_t>(matrix.outerStride()), column,
                                  std::min(n, column + kTile));
  }
}

namespace {

// x * 0 is 0 for a finite x and NaN otherwise, and a sum with a NaN is NaN: a vectorised reduction, where
// Eigen's allFinite() tests one entry at a time.
template <typename Block>
bool all_finite(const Block& block) {
  return (block.array() * 0.0).sum() == 0.0;
}

}  // namespace

CovarianceHealth check_covariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance, bool full) {
  CovarianceHealth health;
  // Every writer of P keeps it symmetric (the updates mirror their lower triangle), so the cheap check,
  // run every frame, reads the lower half; the full one reads the whole matrix.
  if (full) {
    health.finite = all_finite(covariance);
  } else {
    for (Eigen::Index column = 0; column < covariance.cols() && health.finite; ++column) {
      health.finite = all_finite(covariance.col(column).tail(covariance.rows() - column));
    }
  }
  if (!health.finite) return health;
  if ((covariance.diagonal().array() < 0.0).any()) health.positive_semidefinite = false;
  if (!full) return health;
  health.symmetric = covariance == covariance.transpose();
  if (!health.positive_semidefinite || covariance.size() == 0) return health;
  // lambda_min(P) > -t  <=>  P + t I is positive definite, which Cholesky decides. The tolerance admits
  // the legitimate zero eigenvalues (the gauge of the first pose, the norm direction of q) that rounding
  // makes tiny of either sign, and catches any real loss of definiteness.
  constexpr double kRelativeTolerance = 1e-9;
  Eigen::MatrixXd shifted = covariance;
  shifted.diagonal().array() += kRelativeTolerance * std::max(covariance.diagonal().maxCoeff(), 1e-300);
  health.positive_semidefinite = Eigen::LLT<Eigen::MatrixXd>(shifted).info() == Eigen::Success;
  return health;
}

bool repair_covariance(Eigen::Ref<Eigen::MatrixXd> covariance) {
  if (!covariance.allFinite()) return false;
  const Eigen::MatrixXd symmetric = 0.5 * (covariance + covariance.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd clipped = solver.eigenvalues().cwiseMax(0.0);
  covariance = solver.eigenvectors() * clipped.asDiagonal() * solver.eigenvectors().transpose();
  mirror_lower_triangle(covariance);
  return true;
}

}  // namespace kazeslam::slam
