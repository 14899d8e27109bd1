#pragma once
#include <stdexcept>
#include <string>

namespace dedstream::io {

// A problem with a case: a malformed file, an unknown key, a value of the wrong
// type or out of range. The message names the key, the value and what is allowed.
class CaseError : public std::runtime_error {
public:
    explicit CaseError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace dedstream::io
