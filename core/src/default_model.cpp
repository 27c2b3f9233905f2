// The shipped default SPA model: SRT M3064 fitted from the study's Table 4
// (tests/data/spa_calibration_srt_m3064.csv). Core may not read files, so the fitted lines are
// embedded here. They were generated once by running fit_spa_model() with the default FitOptions
// on that table and printing SpaModel::to_text() (exact shortest round-trip digits); the test
// DefaultModel.EqualsAFreshFitOfTable4 refits the table and checks these constants are not stale.
#include "spg/core/spa_model.hpp"

namespace spg {
namespace {

SpaModel make_default() {
  // pressure_kpa, slope_n_per_mm, intercept_n, slope_ci95_n_per_mm, intercept_ci95_n, rmse_n,
  // points_used, mean_deflection_mm
  const std::vector<SpaLine> lines = {
      {10, -0.039522284088698706, 0.24890011670881157, 0.0005224841518335741, 0.0018617433865464202,
       0.0025455529627524042, 31, 3.0451612903225804},
      {20, -0.039974738675958174, 0.4739477351916375, 0.0007777056207049578, 0.0036144491006906447,
       0.0056821413074369855, 41, 4},
      {30, -0.039896341463414635, 0.685780487804878, 0.0009970981855882725, 0.004634093600780413,
       0.00728508658940373, 41, 4},
      {40, -0.032108013937282215, 0.8761637630662019, 0.000966806777078503, 0.00449331185595061,
       0.007063768832438325, 41, 4},
      {50, -0.032567730392872744, 1.115690503140061, 0.0008651867834583922, 0.0039500301342053545,
       0.00616597494515215, 40, 3.9200000000000004},
      {60, -0.03147299651567945, 1.3197944250871083, 0.001604916107379049, 0.007458976027126909,
       0.011725979427078263, 41, 4},
      {70, -0.0272317073170731, 1.5093658536585364, 0.001803464848413767, 0.008381747188052404,
       0.013176633727288065, 41, 4},
      {80, -0.025034843205574968, 1.7377979094076659, 0.002521640487576157, 0.011719525936205767,
       0.018423831840091366, 41, 4},
      {90, -0.033597560975609696, 1.9802439024390244, 0.0028307112736271336, 0.013155957144815367,
       0.020681992040541462, 41, 4},
      {100, -0.035112369337979, 2.1961080139372817, 0.00304657888862895, 0.014159219158280426,
       0.022259183023201286, 41, 4},
  };
  SpaModel model(lines, "SRT M3064 (study Table 4)");
  model.set_calibrated_deflection_mm(8.0);  // Table 4 imposed 0..8 mm
  return model;
}

}  // namespace

const SpaModel& default_srt_m3064_model() {
  static const SpaModel model = make_default();
  return model;
}

}  // namespace spg
