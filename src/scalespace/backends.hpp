// Factories of the concrete backends, each defined in its own translation unit.
#pragma once

#include <memory>
#include <string>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::scalespace {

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
