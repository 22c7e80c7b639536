// The pose of the camera part of the state, for matchers.
#include "kazeslam/slam/matcher.hpp"

namespace kazeslam::slam {

CameraPose camera_pose(const FilterState& state) {
  return {state.position(), rotation_matrix(state.orientation().normalized())};
}

}  // namespace kazeslam::slam
