#include "lnss/core/error.hpp"

#include <utility>

namespace lnss {
namespace {

// The one message template of InputError: "<file>:<line>: field '<f>': expected <e>, <d>".
std::string formatInput(const std::string& file, std::size_t line, const std::string& field,
                        const std::string& expected, const std::string& detail) {
  std::string msg;
  msg.reserve(file.size() + field.size() + expected.size() + detail.size() + 40);
  msg += file.empty() ? std::string_view("<input>") : std::string_view(file);
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!field.empty()) msg += "field '" + field + "': ";
  msg += "expected " + expected;
  if (!detail.empty()) msg += ", " + detail;
  return msg;
}

}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string field,
                       std::string expected, std::string detail)
    : Error(formatInput(file, line, field, expected, detail)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      expected_(std::move(expected)) {}

CoverageError::CoverageError(std::string dataset, std::string epoch, std::string span)
    : Error("epoch " + epoch + " is outside the span of " + dataset + " (" + span + ")") {}

}  // namespace lnss
