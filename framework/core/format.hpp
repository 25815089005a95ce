#pragma once
// Numbers as text for files people read and programs parse back.
#include <string>

namespace vb {

// The shortest form that reads back to the same double (std::to_chars); "nan", "inf", "-inf".
std::string format_number(double value);

// `s` with & < > " ' written as XML entities, for attribute values and text in .xmf files.
std::string xml_escape(const std::string& s);

}  // namespace vb
