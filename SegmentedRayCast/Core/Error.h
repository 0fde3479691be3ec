#pragma once
/// @file Error.h
/// @brief The one exception type the project throws for bad input.

#include <sstream>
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

/// A number as a message shows it: up to 6 significant digits, no trailing zeros ("0.8", "1e+30").
inline std::string FormatNumber(double value)
{
  std::ostringstream s;
  s.precision(6);
  s << value;
  return s.str();
}

} // namespace segrc
