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

InputError::InputError(const InputError& first, const std::string& message)
    : Error(message),
      file_(first.file_),
      line_(first.line_),
      field_(first.field_),
      expected_(first.expected_) {}

InputError InputError::combine(const std::vector<InputError>& all) {
  if (all.empty()) return InputError("", 0, "", "at least one problem to report");
  if (all.size() == 1) return all.front();
  std::string msg = std::to_string(all.size()) + " problems:";
  for (const InputError& e : all) msg += std::string("\n  ") + e.what();
  return InputError(all.front(), msg);
}

CoverageError::CoverageError(std::string dataset, std::string epoch, std::string span)
    : Error("epoch " + epoch + " is outside the span of " + dataset + " (" + span + ")") {}

}  // namespace lnss
