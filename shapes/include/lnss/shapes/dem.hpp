// lnss/shapes/dem.hpp — PDS3 DEMs (LOLA LDEM .IMG/.LBL): the global simple cylindrical grids and
// the polar stereographic caps, bilinear radius sampling, and one closed terrain mesh of both.
//
// Concept: a Dem is a lines × samples grid of heights, pixel-registered, in one of two projections
// its label declares (IMAGE_MAP_PROJECTION MAP_PROJECTION_TYPE; absent = simple cylindrical):
//  - simple cylindrical, covering the whole body: pixel (line, sample), 0-based, has its centre at
//      lat = 90° − (line + 0.5)·180°/lines,   lon = (sample + 0.5)·360°/samples (east, 0..360),
//    line 0 being the northernmost row (the LOLA LDEM convention);
//  - polar stereographic on a sphere of radius R = A_AXIS_RADIUS (Snyder 1987 eq. 21-33 with
//    k0 = 1, the LOLA DSMAP_POLAR.CAT form): ρ = 2R·tan(45° − |lat|/2), and pixel coordinates
//      sample = SAMPLE_PROJECTION_OFFSET + ρ·sin(lon − λ0)/MAP_SCALE,
//      line   = LINE_PROJECTION_OFFSET   ∓ ρ·cos(lon − λ0)/MAP_SCALE   (− south, + north),
//    0-based with pixel centres at integers: in the south λ0 points up the image and 90° E right,
//    in the north λ0 points down (CENTER_LATITUDE = ±90, λ0 = CENTER_LONGITUDE,
//    MAP_PROJECTION_ROTATION = 0; anything else is refused). A cap covers the points whose
//    bilinear neighbours all lie in the image.
// Samples are SAMPLE_BITS = 16 LSB_INTEGER / MSB_INTEGER or 32 PC_REAL / IEEE_REAL (the LOLA
// "float" products); radius [m] = (DN·SCALING_FACTOR + OFFSET)·unit, height above the reference
// sphere = DN·SCALING_FACTOR·unit, where unit = 1000 when the IMAGE object's UNIT is KILOMETER
// (the float products: km above 1737.4 km) and 1 otherwise. The .IMG must hold exactly
// lines·samples·SAMPLE_BITS/8 bytes, else InputError(file, 0, <label field>, ...). Nothing is
// guessed; detached labels only (^IMAGE a plain file name, no record offset: such labels are refused).
//
// Sampling: bilinear between pixel centres; cylindrical grids wrap in longitude and clamp latitude
// to the first/last row beyond the outermost pixel centres; caps clamp to the image edge (callers
// ask covers() first).
//
// Mesh: `demToMesh(dem, d)` puts lines/d − 1 latitude rings of samples/d vertices at the DEM
// radius, plus one vertex per pole (radius: mean of the polar row), fans at the poles, quads
// split in two, the last column joined to the first (no duplicated seam vertex): closed and
// outward by construction. `surfaceToMesh(surface, d)` does the same for a DemSurface (a global
// grid or the reference sphere, with polar caps laid over it): inside a cap the rings are
// d·MAP_SCALE apart in ρ and there are enough columns for that spacing at the cap's rim.
//
//   Dem ldem = readPds3Dem(dir / "LDEM_4.LBL");            // finds LDEM_4.IMG via ^IMAGE
//   double r_m = ldem.radiusAt_m(0.674 * units::kDegree, 23.473 * units::kDegree);
//   TriangleMesh moon = demToMesh(ldem, 4, FrameId::MoonME);
//   DemSurface s = DemSurface::of({readPds3Dem("LDEM_4.LBL"), readPds3Dem("LDEM_85S_20M.LBL")});
//   TriangleMesh moon2 = surfaceToMesh(s, 20);              // 400 m inside the 85° S cap
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lnss/shapes/mesh.hpp"

namespace lnss::shapes {

//! A parsed PDS3 label: KEY = VALUE statements with the OBJECT path they appear in.
struct Pds3Label {
  struct Entry {
    std::string object;  //!< enclosing OBJECT names joined by '/', "" at top level
    std::string key;
    std::string value;   //!< raw text, quotes and units (<km>) kept
  };
  std::vector<Entry> entries;
  //! First value of `key` in an object whose last name is `object` ("" = anywhere); nullptr if none.
  const std::string* find(std::string_view key, std::string_view object = "") const;
};

//! Parses label text; throws InputError(file_name, line, ...) on malformed statements.
Pds3Label parsePds3Label(std::string_view text, const std::string& file_name);

enum class DemProjection { SimpleCylindrical, PolarStereographic };

//! The polar stereographic parameters of a cap (see the header comment).
struct PolarProjection {
  bool south = true;             //!< CENTER_LATITUDE = −90 (true) or +90
  double center_lon_rad = 0.0;   //!< λ0, CENTER_LONGITUDE
  double sphere_radius_m = 0.0;  //!< R, A_AXIS_RADIUS
  double map_scale_m = 0.0;      //!< MAP_SCALE [m/pixel] at the pole
  double line_offset = 0.0;      //!< LINE_PROJECTION_OFFSET: 0-based line of the pole
  double sample_offset = 0.0;    //!< SAMPLE_PROJECTION_OFFSET: 0-based sample of the pole
};

//! The image geometry a label declares (validated: positive sizes, 16-bit integers or 32-bit
//! reals, finite scale, a supported projection).
struct DemLayout {
  int lines = 0;              //!< rows (north to south for a cylindrical grid)
  int samples = 0;            //!< columns
  int sample_bits = 16;       //!< 16 (integer) or 32 (IEEE real)
  bool real = false;          //!< PC_REAL / IEEE_REAL samples (32 bits)
  bool little_endian = true;  //!< LSB_INTEGER / PC_REAL (true) or MSB_INTEGER / IEEE_REAL
  double scale_m = 1.0;       //!< [m/DN] SCALING_FACTOR × unit
  double offset_m = 0.0;      //!< [m] OFFSET × unit (reference radius)
  std::string image_file;     //!< ^IMAGE file name ("" if absent)
  DemProjection projection = DemProjection::SimpleCylindrical;
  PolarProjection polar;      //!< when projection is PolarStereographic
};
DemLayout demLayout(const Pds3Label& label, const std::string& file_name);

struct Dem {
  std::string name;                  //!< image file name, for messages
  FrameId frame = FrameId::MoonME;   //!< body-fixed frame of the grid
  int lines = 0;
  int samples = 0;
  double offset_m = 0.0;             //!< [m] reference radius
  std::vector<float> heights_m;      //!< [m] row-major, line 0 first (north for cylindrical)
  DemProjection projection = DemProjection::SimpleCylindrical;
  PolarProjection polar;

  double height_m(int line, int sample) const;   //!< [m] above the reference radius
  double radius_m(int line, int sample) const;   //!< [m] height + offset
  //! [m] bilinear radius at planetocentric lat/lon [rad] (lon any value, wrapped).
  double radiusAt_m(double lat_rad, double lon_rad) const;
  //! Whether the grid covers the point (always for a cylindrical grid).
  bool covers(double lat_rad, double lon_rad) const;
  //! A cap's radius where it covers the point (one projection), else nullopt; nullopt for a
  //! cylindrical grid.
  std::optional<double> capRadiusAt_m(double lat_rad, double lon_rad) const;
  //! Fractional 0-based (line, sample) of a point in a cap (pixel centres at integers).
  std::pair<double, double> capPixel(double lat_rad, double lon_rad) const;
  //! [rad] |latitude| of the largest polar circle a cap covers (its inscribed circle).
  double capEdgeLatitude_rad() const;
  double minHeight_m() const;  //!< [m]
  double maxHeight_m() const;  //!< [m]

 private:
  bool inImage(double line, double sample) const;
  double radiusAtPixel_m(double line, double sample, bool wrap) const;
};

//! Where a surface has terrain: everywhere (a global grid) or only inside polar caps.
struct DemCoverage {
  bool global = false;
  struct Cap { bool south; double edge_lat_rad; std::string name; };  //!< covers |lat| >= edge
  std::vector<Cap> caps;
  bool covers(double lat_rad) const;
  std::string describe() const;  //!< "LDEM_4.IMG (global)", "ldem_85s.img (lat <= -85.02°)", ...
};

//! A body surface: at most one global cylindrical grid (else the sphere of the caps' reference
//! radius) with polar-stereographic caps laid over it (at most one per pole).
struct DemSurface {
  std::vector<Dem> dems;        //!< as given; `of` validates and orders them (global first)
  double sphere_radius_m = 0.0; //!< used where no grid covers (no global grid)
  static DemSurface of(std::vector<Dem> dems);
  const Dem* global() const;
  double radiusAt_m(double lat_rad, double lon_rad) const;
  DemCoverage coverage() const;
  std::string name() const;
};

//! Reads a PDS3 label and its image (`image` empty: the label's ^IMAGE next to the label).
Dem readPds3Dem(const std::filesystem::path& label, const std::filesystem::path& image = {},
                FrameId frame = FrameId::MoonME);

//! Closed mesh at every `decimation`-th pixel (1 = full resolution), see the header comment.
TriangleMesh demToMesh(const Dem& dem, int decimation, FrameId frame = FrameId::MoonME);
//! Same with explicit ring and column counts (rings − 1 latitude rings + 2 poles).
TriangleMesh demToMeshGrid(const Dem& dem, int rings, int columns, FrameId frame = FrameId::MoonME);
//! Closed mesh of a DemSurface (see the header comment); `decimation` applies to every grid.
TriangleMesh surfaceToMesh(const DemSurface& surface, int decimation, FrameId frame = FrameId::MoonME);

}  // namespace lnss::shapes
