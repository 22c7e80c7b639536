// What the fuzz targets share: the input written where a reader expects a file, a reader of the input's
// bytes as parameters, and the one rule every target checks: bad input comes back as an exception whose
// message names what was wrong (the file, for a reader), never as a crash, a hang or a silent result.
// A broken rule aborts with the reason, which libFuzzer reports as a crash with its input.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace kazeslam::fuzz {

[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "fuzz target: %s\n", why.c_str());
  std::abort();
}

// A directory of this process's own under the temporary directory, removed at exit.
inline const std::filesystem::path& scratch_directory() {
  struct Scratch {
    std::filesystem::path path;
    Scratch() : path(std::filesystem::temp_directory_path() / ("kazeslam-fuzz-" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Scratch() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Scratch scratch;
  return scratch.path;
}

// Writes bytes to `relative` under the scratch directory (its folders made as needed) and returns its path.
inline std::filesystem::path write_scratch_file(const std::filesystem::path& relative, std::string_view bytes) {
  const std::filesystem::path path = scratch_directory() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) fail("cannot write the scratch file " + path.string());
  return path;
}

// Runs `read` on input that may be bad. It either succeeds, and then `check` holds for what it returned,
// or throws std::runtime_error or std::invalid_argument with a message that contains `must_name` (the
// file's name, so that a user knows which file to fix). Anything else aborts.
template <typename Read, typename Check>
void expect_result_or_clear_error(Read&& read, Check&& check, const std::string& must_name) {
  try {
    check(read());
  } catch (const std::runtime_error& error) {
    if (std::string_view(error.what()).find(must_name) == std::string_view::npos) {
      fail("runtime_error without '" + must_name + "': " + error.what());
    }
  } catch (const std::invalid_argument& error) {
    if (std::string_view(error.what()).find(must_name) == std::string_view::npos) {
      fail("invalid_argument without '" + must_name + "': " + error.what());
    }
  } catch (const std::exception& error) {
    fail(std::string("an exception of another kind: ") + error.what());
  }
}

// The input written as the scratch file `name` and read by `read(path)`, held to
// expect_result_or_clear_error with `check(result, path)`: the error must name that file.
template <typename Read, typename Check>
void read_as_file(std::string_view name, const std::uint8_t* data, std::size_t size, Read&& read, Check&& check) {
  const std::filesystem::path path = write_scratch_file(name, {reinterpret_cast<const char*>(data), size});
  expect_result_or_clear_error([&] { return read(path); }, [&](const auto& result) { check(result, path); },
                               path.filename().string());
}

// The input read front to back as small parameters, then the rest as bytes; past its end every
// parameter reads as 0, so that any input is a valid case.
class InputBytes {
 public:
  InputBytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return offset_ < size_ ? data_[offset_++] : 0; }
  // A value in [low, high].
  int in_range(int low, int high) { return low + byte() % (high - low + 1); }
  std::string_view rest() const {
    return {reinterpret_cast<const char*>(data_ + offset_), size_ - std::min(offset_, size_)};
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace kazeslam::fuzz
