#include "scalespace/opencl_context.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <unistd.h>

#include "scalespace/opencl_kernel_sources.hpp"

namespace kazeslam::scalespace::opencl {

namespace {

struct ErrorName {
  cl_int status;
  std::string_view name;
};

constexpr std::array kErrorNames = {
    ErrorName{CL_DEVICE_NOT_FOUND, "CL_DEVICE_NOT_FOUND"},
    ErrorName{CL_DEVICE_NOT_AVAILABLE, "CL_DEVICE_NOT_AVAILABLE"},
    ErrorName{CL_COMPILER_NOT_AVAILABLE, "CL_COMPILER_NOT_AVAILABLE"},
    ErrorName{CL_MEM_OBJECT_ALLOCATION_FAILURE, "CL_MEM_OBJECT_ALLOCATION_FAILURE"},
    ErrorName{CL_OUT_OF_RESOURCES, "CL_OUT_OF_RESOURCES"},
    ErrorName{CL_OUT_OF_HOST_MEMORY, "CL_OUT_OF_HOST_MEMORY"},
    ErrorName{CL_PROFILING_INFO_NOT_AVAILABLE, "CL_PROFILING_INFO_NOT_AVAILABLE"},
    ErrorName{CL_MEM_COPY_OVERLAP, "CL_MEM_COPY_OVERLAP"},
    ErrorName{CL_IMAGE_FORMAT_MISMATCH, "CL_IMAGE_FORMAT_MISMATCH"},
    ErrorName{CL_IMAGE_FORMAT_NOT_SUPPORTED, "CL_IMAGE_FORMAT_NOT_SUPPORTED"},
    ErrorName{CL_BUILD_PROGRAM_FAILURE, "CL_BUILD_PROGRAM_FAILURE"},
    ErrorName{CL_MAP_FAILURE, "CL_MAP_FAILURE"},
    ErrorName{CL_MISALIGNED_SUB_BUFFER_OFFSET, "CL_MISALIGNED_SUB_BUFFER_OFFSET"},
    ErrorName{CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST, "CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST"},
    ErrorName{CL_COMPILE_PROGRAM_FAILURE, "CL_COMPILE_PROGRAM_FAILURE"},
    ErrorName{CL_LINKER_NOT_AVAILABLE, "CL_LINKER_NOT_AVAILABLE"},
    ErrorName{CL_LINK_PROGRAM_FAILURE, "CL_LINK_PROGRAM_FAILURE"},
    ErrorName{CL_DEVICE_PARTITION_FAILED, "CL_DEVICE_PARTITION_FAILED"},
    ErrorName{CL_KERNEL_ARG_INFO_NOT_AVAILABLE, "CL_KERNEL_ARG_INFO_NOT_AVAILABLE"},
    ErrorName{CL_INVALID_VALUE, "CL_INVALID_VALUE"},
    ErrorName{CL_INVALID_DEVICE_TYPE, "CL_INVALID_DEVICE_TYPE"},
    ErrorName{CL_INVALID_PLATFORM, "CL_INVALID_PLATFORM"},
    ErrorName{CL_INVALID_DEVICE, "CL_INVALID_DEVICE"},
    ErrorName{CL_INVALID_CONTEXT, "CL_INVALID_CONTEXT"},
    ErrorName{CL_INVALID_QUEUE_PROPERTIES, "CL_INVALID_QUEUE_PROPERTIES"},
    ErrorName{CL_INVALID_COMMAND_QUEUE, "CL_INVALID_COMMAND_QUEUE"},
    ErrorName{CL_INVALID_HOST_PTR, "CL_INVALID_HOST_PTR"},
    ErrorName{CL_INVALID_MEM_OBJECT, "CL_INVALID_MEM_OBJECT"},
    ErrorName{CL_INVALID_IMAGE_FORMAT_DESCRIPTOR, "CL_INVALID_IMAGE_FORMAT_DESCRIPTOR"},
    ErrorName{CL_INVALID_IMAGE_SIZE, "CL_INVALID_IMAGE_SIZE"},
    ErrorName{CL_INVALID_SAMPLER, "CL_INVALID_SAMPLER"},
    ErrorName{CL_INVALID_BINARY, "CL_INVALID_BINARY"},
    ErrorName{CL_INVALID_BUILD_OPTIONS, "CL_INVALID_BUILD_OPTIONS"},
    ErrorName{CL_INVALID_PROGRAM, "CL_INVALID_PROGRAM"},
    ErrorName{CL_INVALID_PROGRAM_EXECUTABLE, "CL_INVALID_PROGRAM_EXECUTABLE"},
    ErrorName{CL_INVALID_KERNEL_NAME, "CL_INVALID_KERNEL_NAME"},
    ErrorName{CL_INVALID_KERNEL_DEFINITION, "CL_INVALID_KERNEL_DEFINITION"},
    ErrorName{CL_INVALID_KERNEL, "CL_INVALID_KERNEL"},
    ErrorName{CL_INVALID_ARG_INDEX, "CL_INVALID_ARG_INDEX"},
    ErrorName{CL_INVALID_ARG_VALUE, "CL_INVALID_ARG_VALUE"},
    ErrorName{CL_INVALID_ARG_SIZE, "CL_INVALID_ARG_SIZE"},
    ErrorName{CL_INVALID_KERNEL_ARGS, "CL_INVALID_KERNEL_ARGS"},
    ErrorName{CL_INVALID_WORK_DIMENSION, "CL_INVALID_WORK_DIMENSION"},
    ErrorName{CL_INVALID_WORK_GROUP_SIZE, "CL_INVALID_WORK_GROUP_SIZE"},
    ErrorName{CL_INVALID_WORK_ITEM_SIZE, "CL_INVALID_WORK_ITEM_SIZE"},
    ErrorName{CL_INVALID_GLOBAL_OFFSET, "CL_INVALID_GLOBAL_OFFSET"},
    ErrorName{CL_INVALID_EVENT_WAIT_LIST, "CL_INVALID_EVENT_WAIT_LIST"},
    ErrorName{CL_INVALID_EVENT, "CL_INVALID_EVENT"},
    ErrorName{CL_INVALID_OPERATION, "CL_INVALID_OPERATION"},
    ErrorName{CL_INVALID_GL_OBJECT, "CL_INVALID_GL_OBJECT"},
    ErrorName{CL_INVALID_BUFFER_SIZE, "CL_INVALID_BUFFER_SIZE"},
    ErrorName{CL_INVALID_MIP_LEVEL, "CL_INVALID_MIP_LEVEL"},
    ErrorName{CL_INVALID_GLOBAL_WORK_SIZE, "CL_INVALID_GLOBAL_WORK_SIZE"},
    ErrorName{CL_INVALID_PROPERTY, "CL_INVALID_PROPERTY"},
    ErrorName{CL_INVALID_IMAGE_DESCRIPTOR, "CL_INVALID_IMAGE_DESCRIPTOR"},
    ErrorName{CL_INVALID_COMPILER_OPTIONS, "CL_INVALID_COMPILER_OPTIONS"},
    ErrorName{CL_INVALID_LINKER_OPTIONS, "CL_INVALID_LINKER_OPTIONS"},
    ErrorName{CL_INVALID_DEVICE_PARTITION_COUNT, "CL_INVALID_DEVICE_PARTITION_COUNT"},
    // cl_khr_icd: the ICD loader found no platform.
    ErrorName{-1001, "CL_PLATFORM_NOT_FOUND_KHR"},
};

// A string property of a platform or device: clGetPlatformInfo or clGetDeviceInfo asked for the size, then
// for the text, whose terminating NUL is dropped.
template <class Handle, class Info, class Query>
std::string info_string(Query query, const char* query_name, Handle handle, Info what) {
  std::size_t size = 0;
  check(query(handle, what, 0, nullptr, &size), query_name);
  std::string text(size, '\0');
  check(query(handle, what, size, text.data(), nullptr), query_name);
  text.resize(std::strlen(text.c_str()));
  return text;
}

std::string platform_string(cl_platform_id platform, cl_platform_info what) {
  return info_string(clGetPlatformInfo, "clGetPlatformInfo", platform, what);
}

std::string device_string(cl_device_id device, cl_device_info what) {
  return info_string(clGetDeviceInfo, "clGetDeviceInfo", device, what);
}

template <class T>
T device_value(cl_device_id device, cl_device_info what) {
  T value{};
  check(clGetDeviceInfo(device, what, sizeof(T), &value, nullptr), "clGetDeviceInfo");
  return value;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool is_index(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string device_list(const std::vector<DeviceInfo>& devices) {
  std::string list;
  for (const DeviceInfo& d : devices) list += "\n  " + d.describe();
  return list;
}

// 64-bit FNV-1a: the cache key and the checksum of a cached binary (not a defence against tampering,
// which the cache directory's permissions are; a corrupt entry only has to be noticed).
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << std::hex;
  out.width(16);
  out.fill('0');
  out << value;
  return out.str();
}

// A cache entry: magic, key length, key, binary length, binary checksum, binary.
constexpr std::string_view kCacheMagic = "KZSLCLB1";

void append_u64(std::string& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

bool read_u64(std::string_view& in, std::uint64_t& value) {
  if (in.size() < 8) return false;
  value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  in.remove_prefix(8);
  return true;
}

// The binary of a valid entry for `key`, or nothing.
std::string read_cache_entry(const std::filesystem::path& file, std::string_view key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string_view view = content;
  if (!view.starts_with(kCacheMagic)) return {};
  view.remove_prefix(kCacheMagic.size());
  std::uint64_t key_size = 0, binary_size = 0, checksum = 0;
  if (!read_u64(view, key_size) || key_size > view.size() || view.substr(0, key_size) != key) return {};
  view.remove_prefix(key_size);
  if (!read_u64(view, binary_size) || !read_u64(view, checksum) || binary_size != view.size()) return {};
  if (binary_size == 0 || fnv1a(view) != checksum) return {};
  return std::string(view);
}

// Writes the entry next to its final name and renames it into place, so that a reader never sees half
// an entry; any failure leaves the cache as it was.
void write_cache_entry(const std::filesystem::path& file, std::string_view key, std::string_view binary) {
  static std::atomic<unsigned> counter{0};
  std::error_code error;
  std::filesystem::create_directories(file.parent_path(), error);
  if (error) return;
  std::string entry(kCacheMagic);
  append_u64(entry, key.size());
  entry += key;
  append_u64(entry, binary.size());
  append_u64(entry, fnv1a(binary));
  entry += binary;
  std::filesystem::path temporary = file;
  temporary += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(entry.data(), static_cast<std::streamsize>(entry.size()));
    if (!out) {
      out.close();
      std::filesystem::remove(temporary, error);
      return;
    }
  }
  std::filesystem::rename(temporary, file, error);
  if (error) std::filesystem::remove(temporary, error);
}

std::string build_log(cl_program program, cl_device_id device) {
  std::size_t size = 0;
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size) != CL_SUCCESS) return {};
  std::string log(size, '\0');
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr) != CL_SUCCESS) {
    return {};
  }
  log.resize(std::strlen(log.c_str()));
  return log;
}

// The program built from a cached binary, or nothing when the driver rejects it.
Program program_from_binary(cl_context context, const DeviceInfo& device, const std::string& binary,
                            const std::string& options) {
  const std::size_t size = binary.size();
  const auto* bytes = reinterpret_cast<const unsigned char*>(binary.data());
  cl_int binary_status = CL_SUCCESS;
  cl_int status = CL_SUCCESS;
  Program program(clCreateProgramWithBinary(context, 1, &device.id, &size, &bytes, &binary_status, &status));
  if (status != CL_SUCCESS || binary_status != CL_SUCCESS) return {};
  if (clBuildProgram(program.get(), 1, &device.id, options.c_str(), nullptr, nullptr) != CL_SUCCESS) return {};
  return program;
}

Program program_from_source(cl_context context, const DeviceInfo& device, std::string_view source,
                            const std::string& options) {
  const char* text = source.data();
  const std::size_t length = source.size();
  cl_int status = CL_SUCCESS;
  Program program(clCreateProgramWithSource(context, 1, &text, &length, &status));
  check(status, "clCreateProgramWithSource");
  status = clBuildProgram(program.get(), 1, &device.id, options.c_str(), nullptr, nullptr);
  if (status != CL_SUCCESS) {
    throw std::runtime_error("the OpenCL kernels do not build for " + device.describe() + " (options '" + options +
                             "'): " + std::string(error_name(status)) + "\nbuild log:\n" +
                             build_log(program.get(), device.id));
  }
  return program;
}

std::string program_binary(cl_program program) {
  std::size_t size = 0;
  if (clGetProgramInfo(program, CL_PROGRAM_BINARY_SIZES, sizeof(size), &size, nullptr) != CL_SUCCESS) return {};
  if (size == 0) return {};
  std::string binary(size, '\0');
  auto* bytes = reinterpret_cast<unsigned char*>(binary.data());
  if (clGetProgramInfo(program, CL_PROGRAM_BINARIES, sizeof(bytes), &bytes, nullptr) != CL_SUCCESS) return {};
  return binary;
}

}  // namespace

std::string_view error_name(cl_int status) {
  if (status == CL_SUCCESS) return "CL_SUCCESS";
  for (const ErrorName& e : kErrorNames) {
    if (e.status == status) return e.name;
  }
  return "an unknown OpenCL error";
}

void check(cl_int status, std::string_view what) {
  if (status == CL_SUCCESS) return;
  throw std::runtime_error(std::string(what) + " failed: " + std::string(error_name(status)) + " (" +
                           std::to_string(status) + ")");
}

std::string DeviceInfo::describe() const {
  const char* kind = is_gpu() ? "GPU" : (type & CL_DEVICE_TYPE_CPU) != 0 ? "CPU" : "accelerator";
  return name + " (" + platform_name + ", " + kind + ", " + std::to_string(compute_units) + " compute units, device " +
         std::to_string(index) + ")";
}

std::vector<DeviceInfo> list_devices() {
  cl_uint platform_count = 0;
  const cl_int status = clGetPlatformIDs(0, nullptr, &platform_count);
  if (status == -1001 || platform_count == 0) return {};  // CL_PLATFORM_NOT_FOUND_KHR: no driver installed
  check(status, "clGetPlatformIDs");
  std::vector<cl_platform_id> platforms(platform_count);
  check(clGetPlatformIDs(platform_count, platforms.data(), nullptr), "clGetPlatformIDs");

  std::vector<DeviceInfo> devices;
  for (cl_platform_id platform : platforms) {
    cl_uint count = 0;
    const cl_int found = clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 0, nullptr, &count);
    if (found == CL_DEVICE_NOT_FOUND || count == 0) continue;
    check(found, "clGetDeviceIDs");
    std::vector<cl_device_id> ids(count);
    check(clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, count, ids.data(), nullptr), "clGetDeviceIDs");
    const std::string platform_name = platform_string(platform, CL_PLATFORM_NAME);
    for (cl_device_id id : ids) {
      DeviceInfo d;
      d.platform = platform;
      d.id = id;
      d.index = devices.size();
      d.name = device_string(id, CL_DEVICE_NAME);
      d.platform_name = platform_name;
      d.version = device_string(id, CL_DEVICE_VERSION);
      d.driver_version = device_string(id, CL_DRIVER_VERSION);
      d.type = device_value<cl_device_type>(id, CL_DEVICE_TYPE);
      const auto fp_config = device_value<cl_device_fp_config>(id, CL_DEVICE_SINGLE_FP_CONFIG);
      d.correctly_rounded_divide_sqrt = (fp_config & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0;
      d.global_memory = device_value<cl_ulong>(id, CL_DEVICE_GLOBAL_MEM_SIZE);
      d.max_allocation = device_value<cl_ulong>(id, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
      d.max_work_group_size = device_value<std::size_t>(id, CL_DEVICE_MAX_WORK_GROUP_SIZE);
      d.local_memory = device_value<cl_ulong>(id, CL_DEVICE_LOCAL_MEM_SIZE);
      d.preferred_float_vector_width = device_value<cl_uint>(id, CL_DEVICE_PREFERRED_VECTOR_WIDTH_FLOAT);
      d.compute_units = device_value<cl_uint>(id, CL_DEVICE_MAX_COMPUTE_UNITS);
      devices.push_back(std::move(d));
    }
  }
  return devices;
}

DeviceInfo select_device(const std::string& selection) {
  std::string wanted = selection;
  const char* variable = "KAZESLAM_OPENCL_DEVICE";
  const bool from_environment = wanted.empty() && std::getenv(variable) != nullptr;
  if (from_environment) wanted = std::getenv(variable);
  const std::string origin = from_environment ? std::string(" (from $") + variable + ")" : "";

  const std::vector<DeviceInfo> devices = list_devices();
  if (devices.empty()) {
    throw std::runtime_error("no OpenCL platform with a device found (install an OpenCL driver, e.g. the "
                             "pocl-opencl-icd package, and check with clinfo)");
  }
  if (wanted.empty()) {
    const auto gpu = std::find_if(devices.begin(), devices.end(), [](const DeviceInfo& d) { return d.is_gpu(); });
    return gpu != devices.end() ? *gpu : devices.front();
  }
  if (is_index(wanted)) {
    const std::size_t index = std::stoul(wanted);
    if (index < devices.size()) return devices[index];
    throw std::runtime_error("no OpenCL device with index " + wanted + origin + "; the devices are:" +
                             device_list(devices));
  }
  const std::string needle = lower(wanted);
  for (const DeviceInfo& d : devices) {
    if (lower(d.name).find(needle) != std::string::npos || lower(d.platform_name).find(needle) != std::string::npos) {
      return d;
    }
  }
  throw std::runtime_error("no OpenCL device matches '" + wanted + "'" + origin + "; the devices are:" +
                           device_list(devices));
}

std::filesystem::path default_program_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::filesystem::path(xdg) / "kazeslam" / "opencl";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".cache" / "kazeslam" / "opencl";
  }
  return {};
}

BuiltProgram build_program(cl_context context, const DeviceInfo& device, std::string_view source,
                           const std::string& options, const std::filesystem::path& cache_dir) {
  BuiltProgram built;
  std::string key;
  if (!cache_dir.empty()) {
    key = "kazeslam OpenCL program\nsource " + hex(fnv1a(source)) + "\nplatform " + device.platform_name +
          "\ndevice " + device.name + "\nversion " + device.version + "\ndriver " + device.driver_version +
          "\noptions " + options + "\n";
    built.cache_file = cache_dir / (hex(fnv1a(key)) + ".clbin");
    const std::string binary = read_cache_entry(built.cache_file, key);
    if (!binary.empty()) {
      built.program = program_from_binary(context, device, binary, options);
      if (built.program) {
        built.origin = ProgramOrigin::Cached;
        return built;
      }
    }
  }
  built.program = program_from_source(context, device, source, options);
  built.origin = ProgramOrigin::Built;
  if (!cache_dir.empty()) {
    const std::string binary = program_binary(built.program.get());
    if (!binary.empty()) write_cache_entry(built.cache_file, key, binary);
  }
  return built;
}

int kernel_vector_width(const DeviceInfo& device, int requested) {
  if (requested != 0) {
    if (requested != 4 && requested != 8 && requested != 16) {
      throw std::invalid_argument("OpenCL vector width " + std::to_string(requested) + " (expected 0, 4, 8 or 16)");
    }
    return requested;
  }
  if (device.is_gpu()) return 4;
  int width = 4;
  while (width < 16 && static_cast<cl_uint>(width) < device.preferred_float_vector_width) width *= 2;
  return width;
}

std::string kernel_build_options(const DeviceInfo& device, int vector_width) {
  std::string options = "-cl-std=CL1.2 -DVECTOR_WIDTH=" + std::to_string(vector_width);
  if (device.correctly_rounded_divide_sqrt) options += " -cl-fp32-correctly-rounded-divide-sqrt";
  return options;
}

DeviceContext::DeviceContext(DeviceInfo device, const OpenClOptions& options)
    : device_(std::move(device)), vector_width_(kernel_vector_width(device_, options.vector_width)) {
  cl_int status = CL_SUCCESS;
  const cl_context_properties properties[] = {CL_CONTEXT_PLATFORM,
                                              reinterpret_cast<cl_context_properties>(device_.platform), 0};
  context_ = Context(clCreateContext(properties, 1, &device_.id, nullptr, nullptr, &status));
  check(status, "clCreateContext(" + device_.describe() + ")");
  const std::filesystem::path cache_dir =
      !options.cache_programs ? std::filesystem::path()
      : options.program_cache_dir.empty() ? default_program_cache_dir()
                                          : options.program_cache_dir;
  program_ =
      build_program(context_.get(), device_, kernel_source(), kernel_build_options(device_, vector_width_), cache_dir);
}

std::shared_ptr<const DeviceContext> DeviceContext::acquire(const OpenClOptions& options) {
  static std::mutex mutex;
  // One program per device and vector width.
  static std::map<std::pair<cl_device_id, int>, std::weak_ptr<const DeviceContext>> contexts;
  DeviceInfo device = select_device(options.device);
  const int vector_width = kernel_vector_width(device, options.vector_width);
  const std::lock_guard lock(mutex);
  std::weak_ptr<const DeviceContext>& slot = contexts[{device.id, vector_width}];
  std::shared_ptr<const DeviceContext> context = slot.lock();
  if (!context) {
    context = std::make_shared<const DeviceContext>(std::move(device), options);
    slot = context;
  }
  return context;
}

}  // namespace kazeslam::scalespace::opencl
