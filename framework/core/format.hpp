#pragma once
// Numbers as text for files people read and programs parse back.
#include <string>

namespace vb {

// The shortest form that reads back to the same double (std::to_chars); "nan", "inf", "-inf".
std::string format_number(double value);

}  // namespace vb
