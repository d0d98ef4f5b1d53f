#pragma once
// Layered errors (STYLE.md §7): libraries throw floorcast::core::Error with the context a user needs
// (file, line, key, value, what was expected); mains turn it into one message and exit code 1.
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace floorcast::core {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An artifact that is well-formed but was built from other inputs or by another format
// version: the message says which file to rebuild and how.
class StaleArtifactError : public Error {
 public:
  using Error::Error;
};

// Concatenates its arguments with operator<< into one string.
template <class... Args>
std::string str_cat(Args&&... args) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << std::forward<Args>(args));
  return out.str();
}

template <class... Args>
[[noreturn]] void fail(Args&&... args) {
  throw Error(str_cat(std::forward<Args>(args)...));
}

}  // namespace floorcast::core
