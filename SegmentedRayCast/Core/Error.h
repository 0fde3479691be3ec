#pragma once
/// @file Error.h
/// @brief The one exception type the project throws for bad input.

#include <stdexcept>
#include <string>

namespace segrc
{

/// @brief Bad input or an impossible request. The message names the file (when there is one)
/// and says what is wrong, so that programs can print it as it is and exit non-zero.
class Error : public std::runtime_error
{
public:
  explicit Error(const std::string& message)
    : std::runtime_error(message)
  {
  }
};

} // namespace segrc
