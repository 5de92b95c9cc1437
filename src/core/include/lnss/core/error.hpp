// lnss/core/error.hpp — the typed errors of the toolkit.
//
// The library never prints-and-continues and never exits: it throws one of these, and cli/
// maps the type to an exit code (InputError and UsageError -> 2, the rest -> 1).
//
//   throw InputError("almanac.txt", 12, "Eccentricity", "a number in [0, 1)", "got 'abc'");
//
// Every message follows one template (see error.cpp), so messages read alike everywhere:
//   <file>:<line>: field '<field>': expected <expected>[, <detail>]
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lnss {

//! Base of every lnss error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bad user input: a file, a line in it (0 = whole file), a field and what was expected.
class InputError : public Error {
 public:
  InputError(std::string file, std::size_t line, std::string field, std::string expected,
             std::string detail = {});

  //! Several problems at once (settings validation): the first one's location, every
  //! message in what(), one per line.
  static InputError combine(const std::vector<InputError>& all);

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& expected() const noexcept { return expected_; }

 private:
  InputError(const InputError& first, const std::string& message);
  std::string file_;
  std::size_t line_;
  std::string field_;
  std::string expected_;
};

//! A bad command-line option or value (exit code 2, like InputError).
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& what) : Error(what) {}
};

//! An epoch outside the span a data set covers (ephemeris file, almanac, SP3 table...).
class CoverageError : public Error {
 public:
  CoverageError(std::string dataset, std::string epoch, std::string span);
};

//! A computation that failed to converge or produced a non-finite result.
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& what) : Error(what) {}
};

}  // namespace lnss
