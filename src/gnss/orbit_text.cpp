// orbit_text.cpp — private text helpers of the GNSS orbit readers (see orbit_text.hpp).
#include "orbit_text.hpp"

#include <zlib.h>

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"

namespace lnss::gnss::detail {

std::vector<TextLine> splitLines(std::string_view text) {
  const std::size_t eof = text.find('\x1a');
  if (eof != std::string_view::npos) text = text.substr(0, eof);
  std::vector<TextLine> lines;
  std::size_t pos = 0;
  std::size_t number = 1;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, number});
    ++number;
    pos = end + 1;
  }
  return lines;
}

std::string_view column(std::string_view line, std::size_t start, std::size_t width) {
  if (start >= line.size()) return {};
  return line.substr(start, width);
}

std::optional<double> parseDouble(std::string_view s) {
  s = text::trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  // A number needs at most a few dozen characters; longer fields are not numbers we accept.
  std::array<char, 64> buffer{};
  if (s.empty() || s.size() >= buffer.size()) return std::nullopt;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool allowed = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
                         c == 'E' || c == 'd' || c == 'D';
    if (!allowed) return std::nullopt;
    buffer[i] = (c == 'd' || c == 'D') ? 'E' : c;
  }
  double value = 0.0;
  const char* end = buffer.data() + s.size();
  const auto [ptr, ec] = std::from_chars(buffer.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parseInt(std::string_view s) {
  s = text::trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return value;
}

std::string readWholeFile(const std::string& path, std::size_t max_bytes) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(path, 0, "file", "a readable file", "cannot open it");
  std::string text;
  std::array<char, 1 << 16> chunk{};
  for (;;) {
    const int n = gzread(file, chunk.data(), static_cast<unsigned>(chunk.size()));
    if (n < 0) {
      int code = 0;
      const std::string message = gzerror(file, &code);
      gzclose(file);
      throw InputError(path, 0, "file", "a readable (optionally gzip-compressed) file", message);
    }
    if (n == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      gzclose(file);
      throw InputError(path, 0, "file", "at most " + std::to_string(max_bytes) + " bytes",
                       "the file is larger");
    }
  }
  gzclose(file);
  return text;
}

}  // namespace lnss::gnss::detail
