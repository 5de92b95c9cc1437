// Gravity-file readers on the built-in field and on small malformed texts. Oracles: the
// built-in .gfc file's own text (the embedded copy must be the same bytes) and the values in
// it; for errors, the line and field we broke.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/orbit/gravity_field.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `f` and returns the InputError it throws (fails the test if it does not).
template <class F>
InputError inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", 0, "", "");
}

const char* kCof =
    "COMMENT   1\r\n"
    "CCCC a tiny field\r\n"
    "POTFIELD  3  3  0 4.90280105600000e+12 1.73800000000000e+06 1.00000000000000e+00\r\n"
    "RECOEF    2  0   -9.08901807506000e-05\r\n"
    "RECOEF    2  1   -2.72203236159000e-09-7.57518292083000e-10\r\n"
    "RECOEF    2  2    3.46354993722000e-05 1.67294905383000e-08\r\n"
    "RECOEF    3  3    1.00000000000000e-06-2.00000000000000e-06\r\n"
    "END \r\n";

const char* kGfc =
    "free text before the header\n"
    "begin_of_head\n"
    "product_type gravity_field\n"
    "modelname tiny\n"
    "earth_gravity_constant 4.90280031e+12\n"
    "radius 1.738e+06\n"
    "max_degree 3\n"
    "norm fully_normalized\n"
    "tide_system unknown\n"
    "end_of_head\n"
    "gfc 2 0 -9.092250523496001e-05 0.0\n"
    "gfc 2 2 3.47459737791D-05 -2.48900435163D-10 1e-12 1e-12\n"
    "gfc 3 1 2.636804553722e-05 5.454519551956e-06\n";

std::string replaceLine(std::string text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string l, out;
  int k = 0;
  while (std::getline(in, l)) out += (++k == line ? with : l) + "\n";
  return out;
}

}  // namespace

TEST(GravityReaders, BuiltInFieldIsTheCommittedGfcFile) {
  const std::string path = std::string(LNSS_SOURCE_DIR) + "/src/orbit/data/GL0660B_deg" +
                           std::to_string(kDefaultGravityDegree) + ".gfc";
  EXPECT_EQ(defaultLunarGravityText(), readText(path));
  const GravityField f = defaultLunarGravity();
  EXPECT_EQ(f.degree, kDefaultGravityDegree);
  EXPECT_EQ(f.gm_m3ps2, 4.90280031e12);
  EXPECT_EQ(f.radius_m, 1738.0e3);
  EXPECT_EQ(f.frame, FrameId::MoonPA);
  // GL0660B check values (reference README §3): copied digit for digit by the script.
  EXPECT_EQ(f.cnm(2, 0), -9.092250523496001e-05);
  EXPECT_EQ(f.cnm(2, 2), 3.474597377910000e-05);
  EXPECT_EQ(f.snm(2, 2), -2.489004351630000e-10);
  EXPECT_EQ(f.cnm(0, 0), 1.0);
  EXPECT_EQ(f.cnm(1, 0), 0.0);
}

TEST(GravityReaders, CofByColumnWithTouchingFields) {
  const GravityField f = parseCof(kCof, "tiny.cof");
  EXPECT_EQ(f.degree, 3);
  EXPECT_EQ(f.gm_m3ps2, 4.902801056e12);
  EXPECT_EQ(f.radius_m, 1.738e6);
  EXPECT_EQ(f.cnm(2, 0), -9.08901807506e-5);
  EXPECT_EQ(f.cnm(2, 1), -2.72203236159e-09);
  EXPECT_EQ(f.snm(2, 1), -7.57518292083e-10);  // abuts C̄ with no blank
  EXPECT_EQ(f.snm(3, 3), -2e-6);
}

TEST(GravityReaders, CofUnnormalisedIsNormalised) {
  std::string t = kCof;
  t.replace(t.find("1.00000000000000e+00"), 20, "0.00000000000000e+00");
  const GravityField f = parseCof(t, "u.cof");
  // C̄20 = C20 / √5 (N_20 = √5).
  EXPECT_NEAR(f.cnm(2, 0), -9.08901807506e-5 / std::sqrt(5.0), 1e-20);
}

TEST(GravityReaders, CofErrorsNameLineAndField) {
  // Bad column: a letter inside the n field (columns 7-11) of line 5.
  InputError e = inputErrorOf([] { parseCof(replaceLine(kCof, 5, "RECOEF   x2  1   -2.72203236159000e-09-7.57518292083000e-10"), "a.cof"); });
  EXPECT_EQ(e.line(), 5u);
  EXPECT_EQ(e.field(), "n");
  // Non-numeric C̄ on line 6.
  e = inputErrorOf([] { parseCof(replaceLine(kCof, 6, "RECOEF    2  2    3.4635499372200Xe-05 1.67294905383000e-08"), "b.cof"); });
  EXPECT_EQ(e.line(), 6u);
  EXPECT_EQ(e.field(), "C");
  // Missing S̄ for m > 0 (line cut after C̄), line 6.
  e = inputErrorOf([] { parseCof(replaceLine(kCof, 6, "RECOEF    2  2    3.46354993722000e-05"), "c.cof"); });
  EXPECT_EQ(e.line(), 6u);
  EXPECT_EQ(e.field(), "S");
  // Degree beyond the POTFIELD header (3): n = 4 on line 7.
  e = inputErrorOf([] { parseCof(replaceLine(kCof, 7, "RECOEF    4  3    1.00000000000000e-06-2.00000000000000e-06"), "d.cof"); });
  EXPECT_EQ(e.line(), 7u);
  EXPECT_EQ(e.field(), "n");
  // Truncated: no END; reported at the last line.
  std::string cut = kCof;
  cut = cut.substr(0, cut.find("RECOEF    3"));
  e = inputErrorOf([&] { parseCof(cut, "e.cof"); });
  EXPECT_EQ(e.field(), "END");
  EXPECT_EQ(e.line(), 6u);
  // Bad GM column in POTFIELD (line 3).
  e = inputErrorOf([] { parseCof(replaceLine(kCof, 3, "POTFIELD  3  3  0 4.9028010560000Qe+12 1.73800000000000e+06 1.00000000000000e+00"), "f.cof"); });
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "GM");
  EXPECT_EQ(e.file(), "f.cof");
}

TEST(GravityReaders, GfcHeaderAndData) {
  const GravityField f = parseGfc(kGfc, "tiny.gfc");
  EXPECT_EQ(f.degree, 3);
  EXPECT_EQ(f.gm_m3ps2, 4.90280031e12);
  EXPECT_EQ(f.cnm(2, 2), 3.47459737791e-05);      // Fortran D exponent
  EXPECT_EQ(f.snm(2, 2), -2.48900435163e-10);
  EXPECT_EQ(f.cnm(2, 1), 0.0);                    // absent -> 0
  EXPECT_EQ(f.tide_system, "unknown");
}

TEST(GravityReaders, GfcErrorsNameLineAndField) {
  InputError e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 13, "gfc 4 1 2.6e-05 5.4e-06"), "a.gfc"); });
  EXPECT_EQ(e.line(), 13u);
  EXPECT_EQ(e.field(), "n");  // beyond max_degree 3
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 12, "gfc 2 2 3.47e-05 abc"), "b.gfc"); });
  EXPECT_EQ(e.line(), 12u);
  EXPECT_EQ(e.field(), "S");
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 11, "gfc 2 0"), "c.gfc"); });  // truncated line
  EXPECT_EQ(e.line(), 11u);
  EXPECT_EQ(e.field(), "C");
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 10, "end_of_hea"), "d.gfc"); });
  EXPECT_EQ(e.field(), "end_of_head");
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 6, "radius -1"), "e.gfc"); });
  EXPECT_EQ(e.line(), 6u);
  EXPECT_EQ(e.field(), "radius");
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 7, "nothing here"), "f.gfc"); });
  EXPECT_EQ(e.field(), "max_degree");
  e = inputErrorOf([] { parseGfc(replaceLine(kGfc, 8, "norm weird"), "g.gfc"); });
  EXPECT_EQ(e.field(), "norm");
  e = inputErrorOf([] { parseGfc(std::string(kGfc) + "gfct 2 0 1 2 3\n", "h.gfc"); });
  EXPECT_EQ(e.field(), "key");
  EXPECT_EQ(e.line(), 14u);
  e = inputErrorOf([] { parseGfc(std::string(kGfc) + "gfc 2 2 1e-5 1e-5\n", "i.gfc"); });
  EXPECT_EQ(e.field(), "n m");  // repeated
}

TEST(GravityReaders, GrvNeedsCallerConstants) {
  const char* grv = "0 0 0.0 0.0\n2 0 -0.9092250523496001E-04 0.0\n2 2 0.347459737791E-04 -0.2489E-09\n";
  const GravityField f = parseGrv(grv, "t.grv", kGl0660bGm_m3ps2, kLunarGravityRadius_m);
  EXPECT_EQ(f.degree, 2);
  EXPECT_EQ(f.cnm(0, 0), 1.0);  // stored as 0 in .grv files
  EXPECT_EQ(f.cnm(2, 0), -9.092250523496001e-05);
  EXPECT_THROW(parseGrv(grv, "t.grv", 0.0, 1.0), InputError);
  const InputError e = inputErrorOf([&] { parseGrv("2 0 x 0\n", "u.grv", 1.0, 1.0); });
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "C");
}

TEST(GravityReaders, MissingFileAndUnknownExtension) {
  EXPECT_THROW(readGravityFile("/nonexistent/x.gfc"), InputError);
  EXPECT_THROW(readGravityFile("/nonexistent/x.grv"), InputError);
  EXPECT_THROW(readGravityFile("/nonexistent/x.txt"), InputError);
}
