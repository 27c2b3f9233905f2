// domain::Progress -> spg.v1.OperationProgress (the *Stream methods).
#include "spg/api/requests.hpp"

namespace spg::api {

v1::OperationProgress to_proto(const domain::Progress& p) {
  v1::OperationProgress out;
  out.set_operation_id(p.operation_id);
  out.set_operation(p.operation);
  out.set_phase(p.phase);
  out.set_step(p.step);
  out.set_steps(p.steps);
  out.set_pressure_kpa(p.pressure_kpa);
  out.set_deflection_mm(p.deflection_mm);
  out.set_force_n(p.force_n);
  return out;
}

}  // namespace spg::api
