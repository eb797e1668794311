#include "dodge/sensor_model.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const SensorModel& s) {
  if (!param::in_declared_ranges(s)) return Status::InvalidInput;
  if (!(s.min_range_m < s.max_range_m)) return Status::InvalidInput;
  // Pixel centres run from 0 to width - 1; the image edge is half a pixel further out.
  const bool centre_inside =
      s.cx > -0.5 && s.cx < s.width - 0.5 && s.cy > -0.5 && s.cy < s.height - 0.5;
  return centre_inside ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
