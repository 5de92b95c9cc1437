// lnss/core/read_file.hpp — the one whole-file read behind every parser's read*(path).
#pragma once

#include <filesystem>
#include <string>

namespace lnss {

//! The bytes of `path`. Throws InputError(path, 0, field, expected, "cannot open it") if it
//! cannot be read, so each reader names what it expected ("a readable OEM file", ...).
std::string readFileText(const std::filesystem::path& path, const std::string& expected, const std::string& field = "");

}  // namespace lnss
