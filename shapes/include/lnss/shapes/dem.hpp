// lnss/shapes/dem.hpp — equirectangular (simple cylindrical) DEMs: PDS3 .IMG/.LBL reader,
// bilinear radius sampling, and a closed terrain mesh.
//
// Concept: a Dem is a lines × samples grid of digital numbers (DN) covering the whole body,
// pixel-registered: pixel (line, sample), 0-based, has its centre at
//   lat = 90° − (line + 0.5)·180°/lines,   lon = (sample + 0.5)·360°/samples (east, 0..360),
// line 0 being the northernmost row (the LOLA LDEM convention). Radius [m] = DN·scale + offset;
// height above the reference sphere [m] = DN·scale. Everything the reader needs comes from the
// label (LINES, LINE_SAMPLES, SAMPLE_BITS = 16, SAMPLE_TYPE = LSB_INTEGER or MSB_INTEGER,
// SCALING_FACTOR, OFFSET in the IMAGE object); the .IMG must hold exactly
// lines·samples·2 bytes, else InputError(file, 0, <label field>, ...). Nothing is guessed;
// detached labels only (^IMAGE a plain file name, no record offset: such labels are refused).
//
// Sampling: bilinear between pixel centres, longitude wrapping across 0/360°, latitude clamped
// to the first/last row beyond the outermost pixel centres.
//
// Mesh: `demToMesh(dem, d)` puts lines/d − 1 latitude rings of samples/d vertices at the DEM
// radius, plus one vertex per pole (radius: mean of the polar row), fans at the poles, quads
// split in two, the last column joined to the first (no duplicated seam vertex): closed and
// outward by construction.
//
//   Dem ldem = readPds3Dem(dir / "LDEM_4.LBL");            // finds LDEM_4.IMG via ^IMAGE
//   double r_m = ldem.radiusAt_m(0.674 * units::kDegree, 23.473 * units::kDegree);
//   TriangleMesh moon = demToMesh(ldem, 4, FrameId::MoonME);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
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

//! The image geometry a label declares (validated: positive sizes, 16-bit integers, finite scale).
struct DemLayout {
  int lines = 0;              //!< rows (north to south)
  int samples = 0;            //!< columns (east from 0°)
  bool little_endian = true;  //!< LSB_INTEGER (true) or MSB_INTEGER
  double scale_m = 1.0;       //!< [m/DN] SCALING_FACTOR
  double offset_m = 0.0;      //!< [m] OFFSET (reference radius)
  std::string image_file;     //!< ^IMAGE file name ("" if absent)
};
DemLayout demLayout(const Pds3Label& label, const std::string& file_name);

struct Dem {
  std::string name;                  //!< image file name, for messages
  FrameId frame = FrameId::MoonME;   //!< body-fixed frame of the grid
  int lines = 0;
  int samples = 0;
  double scale_m = 1.0;              //!< [m/DN]
  double offset_m = 0.0;             //!< [m]
  std::vector<std::int16_t> dn;      //!< row-major, line 0 north

  double height_m(int line, int sample) const;   //!< [m] DN·scale at a pixel
  double radius_m(int line, int sample) const;   //!< [m] DN·scale + offset
  //! [m] bilinear radius at planetocentric lat/lon [rad] (lon any value, wrapped).
  double radiusAt_m(double lat_rad, double lon_rad) const;
  double minHeight_m() const;  //!< [m]
  double maxHeight_m() const;  //!< [m]
};

//! Reads a PDS3 label and its image (`image` empty: the label's ^IMAGE next to the label).
Dem readPds3Dem(const std::filesystem::path& label, const std::filesystem::path& image = {},
                FrameId frame = FrameId::MoonME);

//! Closed mesh at every `decimation`-th pixel (1 = full resolution), see the header comment.
TriangleMesh demToMesh(const Dem& dem, int decimation, FrameId frame = FrameId::MoonME);
//! Same with explicit ring and column counts (rings − 1 latitude rings + 2 poles).
TriangleMesh demToMeshGrid(const Dem& dem, int rings, int columns, FrameId frame = FrameId::MoonME);

}  // namespace lnss::shapes
