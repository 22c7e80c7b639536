// OpenCL plumbing of the opencl backend: status checks that name the error, owning handles, device
// selection, and one context and program per device, shared by every backend on that device, with the
// program binary cached on disk. The C API of OpenCL 1.2 only.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kazeslam/scalespace/backend.hpp"

namespace kazeslam::scalespace::opencl {

// "CL_OUT_OF_RESOURCES" for -5, "an unknown OpenCL error" for a code it does not know.
std::string_view error_name(cl_int status);

// Throws std::runtime_error("<what> failed: <error name> (<status>)") unless status is CL_SUCCESS.
void check(cl_int status, std::string_view what);

// Sole owner of one OpenCL object, released with its clRelease function.
template <class Handle, cl_int (*Release)(Handle)>
class Owned {
 public:
  Owned() = default;
  explicit Owned(Handle handle) : handle_(handle) {}
  ~Owned() { reset(); }
  Owned(Owned&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;

  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ != nullptr; }
  void reset() {
    if (handle_ != nullptr) Release(handle_);
    handle_ = nullptr;
  }

 private:
  Handle handle_ = nullptr;
};

using Context = Owned<cl_context, clReleaseContext>;
using Queue = Owned<cl_command_queue, clReleaseCommandQueue>;
using Program = Owned<cl_program, clReleaseProgram>;
using Kernel = Owned<cl_kernel, clReleaseKernel>;
using Buffer = Owned<cl_mem, clReleaseMemObject>;
using Event = Owned<cl_event, clReleaseEvent>;

struct DeviceInfo {
  cl_platform_id platform = nullptr;
  cl_device_id id = nullptr;
  std::size_t index = 0;  // position in list_devices()
  std::string name;
  std::string platform_name;
  std::string version;  // CL_DEVICE_VERSION
  std::string driver_version;
  cl_device_type type = 0;
  bool correctly_rounded_divide_sqrt = false;
  cl_ulong global_memory = 0;
  cl_ulong max_allocation = 0;
  std::size_t max_work_group_size = 0;
  cl_ulong local_memory = 0;  // bytes per work-group
  cl_uint preferred_float_vector_width = 1;
  cl_uint compute_units = 1;

  bool is_gpu() const { return (type & CL_DEVICE_TYPE_GPU) != 0; }
  // "NAME (PLATFORM, GPU, UNITS compute units, device INDEX)"
  std::string describe() const;
};

// Every device of every platform, platforms in clGetPlatformIDs order and then their devices (the
// order `clinfo -l` lists them): the INDEX of a device selection. Empty when there is no platform.
std::vector<DeviceInfo> list_devices();

// The device `selection` names: an INDEX into list_devices(), or a case-insensitive substring of the
// device or platform name. An empty selection uses $KAZESLAM_OPENCL_DEVICE, and without it the first
// GPU, else the first device. Throws std::runtime_error when there is no platform or device, or when
// nothing matches (the message lists the devices).
DeviceInfo select_device(const std::string& selection);

// $XDG_CACHE_HOME/kazeslam/opencl, else $HOME/.cache/kazeslam/opencl; empty when neither is set.
std::filesystem::path default_program_cache_dir();

enum class ProgramOrigin {
  Built,   // compiled from source (and cached when a cache directory was given)
  Cached,  // loaded from the binary cache
};

struct BuiltProgram {
  Program program;
  ProgramOrigin origin = ProgramOrigin::Built;
  std::filesystem::path cache_file;  // the entry read or written; empty without a cache directory
};

// Builds `source` for the device with `options`, or loads its binary from `cache_dir` (empty: no
// cache). The cache key is a hash of the source, the platform and device names and versions, the driver
// version and the options; the entry repeats the key and a checksum of the binary. An entry that is
// unreadable, corrupt, or rejected by the driver is rebuilt from source and rewritten; failing to write
// the cache is not an error. Throws std::runtime_error with the build log when the source does not build.
BuiltProgram build_program(cl_context context, const DeviceInfo& device, std::string_view source,
                           const std::string& options, const std::filesystem::path& cache_dir);

// The context of one device and the scale-space program built for it. Backends on the same device share
// it, so that the program is built once per context; each backend has its own queue and kernels.
class DeviceContext {
 public:
  // The shared context of the device `options` select, created (and its program built or loaded) on
  // the first call for that device. Thread-safe.
  static std::shared_ptr<const DeviceContext> acquire(const OpenClOptions& options);

  DeviceContext(DeviceInfo device, const OpenClOptions& options);

  const DeviceInfo& device() const { return device_; }
  int vector_width() const { return vector_width_; }  // VECTOR_WIDTH of the built program
  cl_context context() const { return context_.get(); }
  cl_program program() const { return program_.program.get(); }
  ProgramOrigin program_origin() const { return program_.origin; }

 private:
  DeviceInfo device_;
  int vector_width_;
  Context context_;
  BuiltProgram program_;
};

// The pixels per work-item of the row kernels (VECTOR_WIDTH of kernels/common.cl): `requested` unless it
// is 0 (OpenClOptions::vector_width; std::invalid_argument unless 0, 4, 8 or 16), else 4 on GPUs, where
// a float4 per work-item keeps loads coalesced, and on other devices their preferred float vector
// width, between 4 and 16 (16 with AVX-512).
int kernel_vector_width(const DeviceInfo& device, int requested);

// The build options of the scale-space kernels on a device for that vector width: OpenCL C 1.2, the
// width, and correctly rounded division and square root where the device offers them (the contrast
// histogram's bins then match the reference's exactly).
std::string kernel_build_options(const DeviceInfo& device, int vector_width);

}  // namespace kazeslam::scalespace::opencl
