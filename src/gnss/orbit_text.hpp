// orbit_text.hpp — private text helpers shared by the almanac, SP3 and RINEX readers.
//
// Not installed, not part of the public interface. Every reader works on a string_view of the
// whole file (so fuzzers and tests can feed buffers) and names a `source` only for messages.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lnss::gnss::detail {

//! One line of a text file, without its line terminator; `number` is 1-based.
struct TextLine {
  std::string_view text;
  std::size_t number;
};

/*! Splits `text` into lines. Accepts LF and CRLF (a lone trailing CR is dropped), a missing
 *  final newline, and a DOS end-of-file byte (Ctrl-Z, 0x1A): text from the first 0x1A on is
 *  ignored. */
std::vector<TextLine> splitLines(std::string_view text);

//! Columns [start, start + width) of `line`, clipped to the line (empty if past its end).
std::string_view column(std::string_view line, std::size_t start, std::size_t width);

/*! A finite decimal number: optional sign ('+' accepted), Fortran 'D'/'d' exponents accepted,
 *  surrounding blanks ignored, nothing else allowed. std::nullopt for anything else (including
 *  an empty field, inf and nan). */
std::optional<double> parseDouble(std::string_view s);

//! A decimal integer (optional sign, surrounding blanks ignored) that fits in an int.
std::optional<int> parseInt(std::string_view s);

/*! Whole contents of the file at `path`, through zlib's gzopen/gzread, so a gzip-compressed
 *  file is inflated and a plain one is read as is. Throws InputError(path, 0, "file", ...)
 *  if the file cannot be opened or read. Files larger than `max_bytes` are refused. */
std::string readWholeFile(const std::string& path, std::size_t max_bytes = std::size_t{1} << 30);

}  // namespace lnss::gnss::detail
