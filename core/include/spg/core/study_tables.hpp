#pragma once
// The study's compression tests of its four elastomer tubes (Table 18 of the study; docs/method.md,
// "Object stiffness"), as CSV text `delta_o_mm,thin_n,slim_n,medium_n,thick_n`. One copy in the
// repository (tests/data/compression_tests.csv, provenance in tests/data/PROVENANCE.md), embedded
// at build time: the daemon seeds its built-in templates from it and the mock builds its tubes.
#include <string>

namespace spg {

const std::string& study_compression_tests_csv();
/// The study's raw blocked-force calibration of one SRT M3064 (Table 4, verbatim, as
/// tests/data/spa_calibration_srt_m3064.csv): `delta_s_mm,pressure_kpa,force_n`. The mock's
/// finger truth is a surface fitted to it (drivers/src/mock/finger_surface.cpp).
const std::string& study_calibration_csv();

}  // namespace spg
