// lnss/core/atomic_file.hpp — "nothing half-written": every output goes to a temporary name in
// the same folder and is renamed when complete (rename is atomic within a file system).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lnss {

//! Writes `text` to `path` through `path`.tmp-<pid> and a rename. The folder must exist (a
//! missing one is the caller's choice to create, not a typo to paper over). Throws InputError if
//! the file cannot be created, Error if the write or the rename fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);
//! The same for text made of parts, written in order (no joined copy of a large file).
void writeFileAtomically(const std::filesystem::path& path, const std::vector<std::string>& parts);

}  // namespace lnss
