#include "lnss/core/atomic_file.hpp"
#include "subcommand.hpp"

namespace lnss::cli {

void writeAtomically(const std::filesystem::path& path, const std::string& text) { writeFileAtomically(path, text); }

}  // namespace lnss::cli
