// The study's four tubes for the mock: their compression curves from the one embedded copy of the
// study's table (spg/core/study_tables.hpp; docs/method.md, "Object stiffness").
#include <stdexcept>
#include <vector>

#include "mock/physics.hpp"
#include "spg/core/classify.hpp"
#include "spg/core/study_tables.hpp"

namespace spg::drivers::mock {

namespace {

const char* label(MockObject which) {
  switch (which) {
    case MockObject::kThin:
      return "thin";
    case MockObject::kSlim:
      return "slim";
    case MockObject::kMedium:
      return "medium";
    case MockObject::kThick:
      return "thick";
    default:
      return "";
  }
}

const std::vector<StiffnessTemplate>& tubes() {
  static const std::vector<StiffnessTemplate> t =
      parse_compression_csv(study_compression_tests_csv());
  return t;
}

const StiffnessTemplate& tube(MockObject which) {
  for (const auto& t : tubes())
    if (t.label == label(which)) return t;
  throw std::logic_error(std::string("the study's table has no tube '") + label(which) + "'");
}

}  // namespace

const std::vector<double>& tube_table_deformation_mm() {
  static const std::vector<double> d = [] {
    std::vector<double> out;
    for (const auto& p : tubes().front().points) out.push_back(p.deformation_mm);
    return out;
  }();
  return d;
}

const std::vector<double>& tube_table_force_n(MockObject which) {
  static const std::vector<std::vector<double>> cols = [] {
    std::vector<std::vector<double>> out;
    for (MockObject o :
         {MockObject::kThin, MockObject::kSlim, MockObject::kMedium, MockObject::kThick}) {
      std::vector<double> f;
      for (const auto& p : tube(o).points) f.push_back(p.force_n);
      out.push_back(std::move(f));
    }
    return out;
  }();
  static const std::vector<double> none;
  switch (which) {
    case MockObject::kThin:
      return cols[0];
    case MockObject::kSlim:
      return cols[1];
    case MockObject::kMedium:
      return cols[2];
    case MockObject::kThick:
      return cols[3];
    default:
      return none;
  }
}

}  // namespace spg::drivers::mock
