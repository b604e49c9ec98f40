#pragma once
// The project's one error type. Every error the engine, its files or the campaign
// tool raise on purpose derives from wheelsoil::Error and says which kind of failure
// it is, so a command maps it to its exit code in one place (campaign/cli/exit_codes.hpp)
// and a caller can tell "the input is wrong" from "the disk is" without parsing text.
// Header-only and dependency-free: engine/dem includes it without depending on anything.
#include <stdexcept>
#include <string>

namespace wheelsoil {

enum class ErrorCategory {
  kBadInput,    // a study, scene, option, query or database the user gave cannot be used
  kBadPhysics,  // the description is well-formed but cannot be simulated (or went unstable)
  kIo,          // a file cannot be read or written, or its content is damaged
  kInternal,    // a broken invariant: a bug, never the user's fault
};

[[nodiscard]] constexpr const char* category_name(ErrorCategory c) {
  switch (c) {
    case ErrorCategory::kBadInput: return "bad input";
    case ErrorCategory::kBadPhysics: return "bad physics";
    case ErrorCategory::kIo: return "I/O";
    case ErrorCategory::kInternal: return "internal";
  }
  return "internal";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorCategory category, const std::string& what) : std::runtime_error(what), category_(category) {}
  [[nodiscard]] ErrorCategory category() const { return category_; }

 private:
  ErrorCategory category_;
};

// One class per category, for code that throws without a more specific type.
template <ErrorCategory C>
class CategoryError : public Error {
 public:
  explicit CategoryError(const std::string& what) : Error(C, what) {}
};
using BadInputError = CategoryError<ErrorCategory::kBadInput>;
using BadPhysicsError = CategoryError<ErrorCategory::kBadPhysics>;
using IoError = CategoryError<ErrorCategory::kIo>;
using InternalError = CategoryError<ErrorCategory::kInternal>;

// A cached or intermediate file (bed, checkpoint, series, outcome) that is damaged,
// truncated, of another run or of an older format: the caller sets it aside and
// rebuilds or reruns, it never uses it.
class IntegrityError : public Error {
 public:
  explicit IntegrityError(const std::string& what) : Error(ErrorCategory::kIo, what) {}
};

}  // namespace wheelsoil
