// volcast::Error: thrown inside the library, caught once at the edge (CLI, bindings).
// Messages name the file, the field, the expected and the found value.
#pragma once

#include <stdexcept>
#include <string>

namespace volcast {

enum class ErrorKind {
  Usage,     // bad arguments (CLI exit code 1)
  BadInput,  // a file or value that is wrong (exit code 2)
  Runtime,   // anything else that failed, GPU failures included (exit code 3)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

// "FILE: FIELD: expected EXPECTED, found FOUND" — the one shape of a bad-input message.
[[noreturn]] void throwBadInput(const std::string& file, const std::string& field,
                                const std::string& expected, const std::string& found);

int exitCodeFor(ErrorKind kind) noexcept;

}  // namespace volcast
