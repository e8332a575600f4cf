#include "measure/column_collapse.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

DepositShape depositShape(const SurfaceProfile& p, double floor_top) {
  DepositShape d;
  // One empty bin inside the heap is the lattice's spacing at a thin front (rings h apart in
  // h-wide bins); two in a row end it.
  double top = -INFINITY;
  size_t end = 0;
  for (size_t b = 0; b < p.z.size(); ++b) {
    if (std::isfinite(p.z[b])) {
      top = std::max(top, p.z[b]);
      end = b + 1;
    } else if (b + 1 >= p.z.size() || !std::isfinite(p.z[b + 1])) {
      break;
    }
  }
  if (end == 0) return d;
  d.found = true;
  // The edge: the farthest grounded particle of the last bin plus half a spacing (its share of
  // the lattice: the start lattice's outermost ring at R0 - h/2 gives R0), so that the runout
  // moves continuously instead of by whole bins (h / R0 = 0.083 at the published h: a quarter
  // of the a = 0.5 column's runout). The bin's outer edge where no reach was measured.
  const double reach = end <= p.reach.size() ? p.reach[end - 1] : 0.0;
  d.radius = reach > 0.0 ? reach + 0.5 * p.bin : double(end) * p.bin;
  d.height = top + 0.5 * p.bin - floor_top;
  return d;
}

ColumnCollapseResult columnCollapse(const SurfaceProfile& initial, const SurfaceProfile& fin, double floor_top,
                                    const std::vector<EnergyBudget>& records) {
  ColumnCollapseResult c;
  c.initial = depositShape(initial, floor_top);
  c.final_shape = depositShape(fin, floor_top);
  if (c.initial.found && c.initial.radius > 0.0) {
    const double R0 = c.initial.radius;
    c.aspect_ratio = c.initial.height / R0;
    c.runout = c.final_shape.found ? (c.final_shape.radius - R0) / R0 : NAN;
    c.final_height = c.final_shape.found ? c.final_shape.height / R0 : NAN;
  }
  if (records.empty()) return c;
  for (const EnergyBudget& e : records) c.kinetic_peak_J = std::max(c.kinetic_peak_J, e.kinetic);
  const double limit = ColumnCollapseResult::kRestFraction * c.kinetic_peak_J;
  c.kinetic_end_over_peak = c.kinetic_peak_J > 0.0 ? records.back().kinetic / c.kinetic_peak_J : 0.0;
  // The earliest record from which the kinetic energy stays below the limit to the end.
  size_t k = records.size();
  while (k > 0 && records[k - 1].kinetic < limit) --k;
  c.at_rest = k < records.size();
  c.rest_time_s = c.at_rest ? records[k].t : NAN;
  const double released = records.front().gravitational - records.back().gravitational;
  double err = 0.0;
  for (const EnergyBudget& e : records) err = std::max(err, std::abs(e.total() - records.front().total()));
  c.energy_error = released > 0.0 ? err / released : NAN;
  return c;
}

}  // namespace crater
