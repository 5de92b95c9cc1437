#include "lnss/core/atomic_file.hpp"

#include <unistd.h>

#include <array>
#include <fstream>
#include <string>
#include <system_error>

#include "lnss/core/error.hpp"

namespace lnss {

namespace {

template <class Parts>
void writeParts(const std::filesystem::path& path, const Parts& parts) {
  std::error_code ec;
  // The process id keeps two writers of the same path (e.g. MPI ranks) off each other's file.
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), 0, "", "a writable output path", "cannot create " + tmp.string());
    for (const auto& text : parts) out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw Error("write failed: " + tmp.string());
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error("cannot rename " + tmp.string() + " to " + path.string());
  }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::string_view text) {
  writeParts(path, std::array<std::string_view, 1>{text});
}

void writeFileAtomically(const std::filesystem::path& path, const std::vector<std::string>& parts) {
  writeParts(path, parts);
}

}  // namespace lnss
