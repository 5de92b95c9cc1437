// lnss/core/atomic_file.hpp — "nothing half-written": every output goes to a temporary name in
// the same folder and is renamed when complete (rename is atomic within a file system).
#pragma once

#include <filesystem>
#include <string_view>

namespace lnss {

//! Writes `text` to `path` (creating its folder) through `path`.tmp and a rename. Throws
//! InputError if the folder or file cannot be created, Error if the write fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

}  // namespace lnss
