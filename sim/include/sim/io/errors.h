#pragma once

#include <stdexcept>
#include <string>

#include "sim/io/one_line.h"

/// The error types the harness's readers and writers throw; each command maps them to its exit
/// status (apps/exit_codes.h: InputError → 2, OutputError → 3).
namespace armsim::sim {

/// Bad user input (a file, an option, a recording): what() is one line naming the file, line and
/// field where there is one; control characters quoted from the input are written out (OneLine).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(OneLine(what)) {}
};

/// A bad scenario or sweep file: "FILE:LINE:COLUMN: KEY: message" (or "--set KEY: message").
class ScenarioError : public InputError {
 public:
  using InputError::InputError;
};

/// An output could not be written (a folder not creatable, a full disk): names the file.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace armsim::sim
