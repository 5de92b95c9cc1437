#include "lnss/core/read_file.hpp"

#include <fstream>
#include <sstream>

#include "lnss/core/error.hpp"

namespace lnss {

std::string readFileText(const std::filesystem::path& path, const std::string& expected, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, field, expected, "cannot open it");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, field, expected, "cannot read it");
  return ss.str();
}

}  // namespace lnss
