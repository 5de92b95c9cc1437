// Private to lnss_timing: whole-file reads for the parsers (clock tables, schedules).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "lnss/core/error.hpp"

namespace lnss::timing::detail {

//! The bytes of `path`; InputError "expected <what>, cannot open it" if unreadable.
inline std::string readWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", what, "cannot open it");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace lnss::timing::detail
