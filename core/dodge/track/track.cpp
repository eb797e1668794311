#include "dodge/track/track.hpp"

namespace dodge {

const char* to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::Tentative: return "tentative";
    case TrackStatus::Confirmed: return "confirmed";
    case TrackStatus::Coasting: return "coasting";
  }
  return "unknown";
}

const char* to_string(MotionLabel label) {
  switch (label) {
    case MotionLabel::Static: return "static";
    case MotionLabel::Dynamic: return "dynamic";
  }
  return "unknown";
}

}  // namespace dodge
