#pragma once
// The ARSDK3 commands dodge sends and the events it reads (BEBOP_PROTOCOL.md section 3):
// payload `u8 project | u8 class | u16 command (LE) | arguments`, packed little-endian.
// One table describes every message of the protocol file, in both directions, so that the
// controller and the fake drone of the tests share one encoder and one decoder.
#include <array>
#include <cstddef>
#include <cstdint>

namespace dodge::bebop {

enum class MessageId : std::uint8_t {
  // controller -> drone
  TakeOff,
  Pcmd,
  Landing,
  Emergency,
  MaxTilt,           // degrees
  MaxVerticalSpeed,  // m/s
  MaxRotationSpeed,  // deg/s
  AllStates,
  AllSettings,
  // drone -> controller
  FlyingStateChanged,
  SpeedChanged,     // m/s, north / east / down
  AttitudeChanged,  // rad, roll / pitch / yaw
  AltitudeChanged,  // m above take-off
  MaxTiltChanged,   // current / min / max
  MaxVerticalSpeedChanged,
  MaxRotationSpeedChanged,
  BatteryStateChanged,  // percent
};
inline constexpr int kMessageCount = 17;

enum class FlyingState : std::uint32_t {
  Landed = 0,
  TakingOff = 1,
  Hovering = 2,
  Flying = 3,
  Landing = 4,
  Emergency = 5,
  UserTakeOff = 6,
  MotorRamping = 7,
  EmergencyLanding = 8,
};
const char* to_string(FlyingState state);
inline bool is_airborne(FlyingState s) {
  return s == FlyingState::TakingOff || s == FlyingState::Hovering || s == FlyingState::Flying ||
         s == FlyingState::Landing || s == FlyingState::EmergencyLanding;
}

// Piloting.PCMD arguments as they go on the wire.
struct PcmdArgs {
  std::uint8_t flag = 0;
  std::int8_t roll = 0;
  std::int8_t pitch = 0;
  std::int8_t yaw = 0;
  std::int8_t gaz = 0;
  std::uint32_t timestamp_and_seq = 0;
};

// One message with its arguments; which fields are meaningful depends on id.
struct Message {
  MessageId id = MessageId::AllStates;
  PcmdArgs pcmd{};                      // Pcmd
  std::array<float, 3> f{{0, 0, 0}};    // settings value in f[0]; xyz; current/min/max
  double altitude_m = 0.0;              // AltitudeChanged
  FlyingState flying_state = FlyingState::Landed;
  std::uint8_t battery_percent = 0;
};

inline constexpr std::size_t kMaxMessageSize = 32;
struct MessageBytes {
  std::array<std::uint8_t, kMaxMessageSize> data{};
  std::size_t size = 0;
};

// The buffer a message travels on (10, 11 or 12 from the controller; 126 or 127 from the drone).
std::uint8_t buffer_of(MessageId id);
const char* to_string(MessageId id);

MessageBytes encode(const Message& message);

enum class DecodeResult : std::uint8_t {
  Ok,
  Unknown,    // a well-formed header naming a command dodge does not use (skipped, not an error)
  Malformed,  // shorter than the header, wrong argument size, or an enum out of range
};
DecodeResult decode(const std::uint8_t* payload, std::size_t size, Message& out);

// Convenience constructors.
Message make_pcmd(const PcmdArgs& args);
Message make_setting(MessageId id, float value);  // MaxTilt, MaxVerticalSpeed, MaxRotationSpeed
Message make_simple(MessageId id);                // TakeOff, Landing, Emergency, AllStates, AllSettings

}  // namespace dodge::bebop
