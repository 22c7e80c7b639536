// Factories of the concrete backends, each defined in its own translation unit.
#pragma once

#include <memory>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::scalespace {

std::unique_ptr<ScaleSpaceBackend> make_reference_backend();
std::unique_ptr<ScaleSpaceBackend> make_cpu_backend();

}  // namespace kazeslam::scalespace
