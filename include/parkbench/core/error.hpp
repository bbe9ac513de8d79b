#pragma once
// The one exception type of parkbench: thrown by loading and set-up, never by hot paths.
#include <sstream>
#include <stdexcept>
#include <string>

namespace parkbench {

//! Error from loading, validation or set-up. The message starts with "[parkbench] " and names
//! the file, the JSON path or the config field, and the offending value.
class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(kPrefix + message) {}
  //! The message without its "[parkbench] " prefix, to wrap in another error's context.
  std::string message() const { return what() + (sizeof kPrefix - 1); }

private:
  static constexpr char kPrefix[] = "[parkbench] ";
};

namespace detail {
//! Formats "field = value (reason)" for validate() messages.
template <class T>
std::string field_message(const std::string& owner, const std::string& field, const T& value,
                          const std::string& reason) {
  std::ostringstream out;
  out << owner << "." << field << " = " << value << ": " << reason;
  return out.str();
}
}  // namespace detail

}  // namespace parkbench
