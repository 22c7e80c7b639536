// Factories of the concrete backends, each defined in its own translation unit.
#pragma once

#include <memory>
#include <string>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::scalespace {

// Throws std::invalid_argument, naming the type or the sizes, unless `image` is what
// ScaleSpaceBackend::compute takes for `plan`.
void check_backend_input(const ScaleSpacePlan& plan, const cv::Mat& image);

// A backend's input as floats in [0, 1], checked: the image itself where it is CV_32FC1, else its CV_8UC1
// values converted into `scratch` by to_unit_float.
cv::Mat1f unit_float_input(const ScaleSpacePlan& plan, const cv::Mat& image, cv::Mat1f& scratch);

std::unique_ptr<ScaleSpaceBackend> make_reference_backend();
std::unique_ptr<ScaleSpaceBackend> make_cpu_backend();
std::unique_ptr<ScaleSpaceBackend> make_opencl_backend(const OpenClOptions& options);

// BackendKind::Auto: the opencl backend when the device selection finds a GPU and the kernels start on
// it, else the cpu backend; `description` says which and why.
struct BackendChoice {
  std::unique_ptr<ScaleSpaceBackend> backend;
  std::string description;
};
BackendChoice choose_auto_backend(const OpenClOptions& options);

}  // namespace kazeslam::scalespace
