// Internal seam between the KVN grammar (oem.cpp) and the XML form (oem_xml.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "lnss/orbit/oem.hpp"

namespace lnss::orbit::detail {

//! The KVN grammar; `reported_lines` (the XML form): the source line named for each text line.
OemFile parseOemKvn(std::string_view text, const std::string& source, const std::vector<std::size_t>* reported_lines = nullptr);
//! Whether the text is the XML form (its first non-blank character is '<').
bool looksLikeXml(std::string_view text);
//! The XML form, translated element by element to KVN and parsed by parseOemKvn.
OemFile parseOemXml(std::string_view text, const std::string& source);
//! The XML form of KVN text written by formatOem.
std::string kvnToXml(std::string_view kvn);

}  // namespace lnss::orbit::detail
