// lnss/<module>/example.hpp — one line saying what this is.
//
// Concept: what the type or function stands for, in the words of the field (cite the standard
// or paper it implements).
// Conventions: frame, time scale, units (SI inside, unit in every name), sign conventions.
//
//   // A five-line example that compiles and shows the common use.
//   ExampleSettings s{.gain_dbi = 14.0};
//   s.validate();
//   Example e(s);
//   double y = e.evaluate(0.1);
#pragma once

namespace lnss::example {

struct ExampleSettings {
  double gain_dbi = 0.0;  //!< [dBi]
  //! Throws InputError listing every problem, before any long computation.
  void validate() const;
};

/*! Given:    x_rad   off-boresight angle [rad]
 *  Returned: the value [unit]
 *  Notes:    assumptions, validity range.
 *  Reference: the equation or section it implements. */
double evaluate(const ExampleSettings& s, double x_rad);

}  // namespace lnss::example
