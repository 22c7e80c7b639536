// An environment variable set (or unset) for the scope of a test and restored afterwards.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace kazeslam::test {

class ScopedEnvironmentVariable {
 public:
  // `value` nullptr unsets the variable.
  ScopedEnvironmentVariable(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    set(value);
  }
  ~ScopedEnvironmentVariable() { set(old_ ? old_->c_str() : nullptr); }
  ScopedEnvironmentVariable(const ScopedEnvironmentVariable&) = delete;
  ScopedEnvironmentVariable& operator=(const ScopedEnvironmentVariable&) = delete;

 private:
  void set(const char* value) const {
    if (value != nullptr) {
      ::setenv(name_, value, 1);
    } else {
      ::unsetenv(name_);
    }
  }

  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace kazeslam::test
