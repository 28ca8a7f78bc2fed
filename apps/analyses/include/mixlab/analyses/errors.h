#pragma once
// Exceptions of the mixture analyses (forces, variability, blend, cracks). Bad input derives from
// std::invalid_argument (exit code 2 at the CLI), a computation that cannot complete from
// std::runtime_error (exit code 1). Messages name the function, the argument and the value.
#include <stdexcept>

namespace mixlab::analyses {

class AnalysisInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class AnalysisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mixlab::analyses
