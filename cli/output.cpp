#include <fstream>

#include "lnss/core/error.hpp"
#include "subcommand.hpp"

namespace lnss::cli {

void writeAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(tmp.string(), 0, "", "a writable output path", "cannot create it");
    out << text;
    if (!out.flush()) throw Error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace lnss::cli
