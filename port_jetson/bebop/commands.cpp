#include "commands.hpp"

#include <cmath>
#include <cstring>

#include "frame.hpp"

namespace dodge::bebop {
namespace {

enum class Args : std::uint8_t { None, Pcmd, Float, Float3, Double, Enum, U8 };

struct Descriptor {
  MessageId id;
  std::uint8_t project;
  std::uint8_t klass;
  std::uint16_t command;
  Args args;
  std::uint8_t buffer;
  const char* name;
};

// BEBOP_PROTOCOL.md section 3, row by row; indexed by MessageId.
constexpr Descriptor kTable[kMessageCount] = {
    {MessageId::TakeOff, 1, 0, 1, Args::None, buffer::kAck, "Piloting.TakeOff"},
    {MessageId::Pcmd, 1, 0, 2, Args::Pcmd, buffer::kNonAck, "Piloting.PCMD"},
    {MessageId::Landing, 1, 0, 3, Args::None, buffer::kAck, "Piloting.Landing"},
    {MessageId::Emergency, 1, 0, 4, Args::None, buffer::kHighPriority, "Piloting.Emergency"},
    {MessageId::MaxTilt, 1, 2, 1, Args::Float, buffer::kAck, "PilotingSettings.MaxTilt"},
    {MessageId::MaxVerticalSpeed, 1, 11, 0, Args::Float, buffer::kAck,
     "SpeedSettings.MaxVerticalSpeed"},
    {MessageId::MaxRotationSpeed, 1, 11, 1, Args::Float, buffer::kAck,
     "SpeedSettings.MaxRotationSpeed"},
    {MessageId::AllStates, 0, 4, 0, Args::None, buffer::kAck, "Common.AllStates"},
    {MessageId::AllSettings, 0, 2, 0, Args::None, buffer::kAck, "Settings.AllSettings"},
    {MessageId::FlyingStateChanged, 1, 4, 1, Args::Enum, buffer::kEvents,
     "PilotingState.FlyingStateChanged"},
    {MessageId::SpeedChanged, 1, 4, 5, Args::Float3, buffer::kNavdata,
     "PilotingState.SpeedChanged"},
    {MessageId::AttitudeChanged, 1, 4, 6, Args::Float3, buffer::kNavdata,
     "PilotingState.AttitudeChanged"},
    {MessageId::AltitudeChanged, 1, 4, 8, Args::Double, buffer::kNavdata,
     "PilotingState.AltitudeChanged"},
    {MessageId::MaxTiltChanged, 1, 6, 1, Args::Float3, buffer::kEvents,
     "PilotingSettingsState.MaxTiltChanged"},
    {MessageId::MaxVerticalSpeedChanged, 1, 12, 0, Args::Float3, buffer::kEvents,
     "SpeedSettingsState.MaxVerticalSpeedChanged"},
    {MessageId::MaxRotationSpeedChanged, 1, 12, 1, Args::Float3, buffer::kEvents,
     "SpeedSettingsState.MaxRotationSpeedChanged"},
    {MessageId::BatteryStateChanged, 0, 5, 1, Args::U8, buffer::kEvents,
     "CommonState.BatteryStateChanged"},
};

constexpr std::size_t kHeader = 4;

std::size_t args_size(Args a) {
  switch (a) {
    case Args::None: return 0;
    case Args::Pcmd: return 9;
    case Args::Float: return 4;
    case Args::Float3: return 12;
    case Args::Double: return 8;
    case Args::Enum: return 4;
    case Args::U8: return 1;
  }
  return 0;
}

const Descriptor& descriptor(MessageId id) { return kTable[static_cast<int>(id)]; }

}  // namespace

const char* to_string(FlyingState state) {
  switch (state) {
    case FlyingState::Landed: return "landed";
    case FlyingState::TakingOff: return "taking_off";
    case FlyingState::Hovering: return "hovering";
    case FlyingState::Flying: return "flying";
    case FlyingState::Landing: return "landing";
    case FlyingState::Emergency: return "emergency";
    case FlyingState::UserTakeOff: return "user_take_off";
    case FlyingState::MotorRamping: return "motor_ramping";
    case FlyingState::EmergencyLanding: return "emergency_landing";
  }
  return "?";
}

std::uint8_t buffer_of(MessageId id) { return descriptor(id).buffer; }
const char* to_string(MessageId id) { return descriptor(id).name; }

MessageBytes encode(const Message& m) {
  const Descriptor& d = descriptor(m.id);
  MessageBytes out;
  std::uint8_t* p = out.data.data();
  p[0] = d.project;
  p[1] = d.klass;
  put_u16(p + 2, d.command);
  std::uint8_t* a = p + kHeader;
  switch (d.args) {
    case Args::None: break;
    case Args::Pcmd:
      a[0] = m.pcmd.flag;
      a[1] = static_cast<std::uint8_t>(m.pcmd.roll);
      a[2] = static_cast<std::uint8_t>(m.pcmd.pitch);
      a[3] = static_cast<std::uint8_t>(m.pcmd.yaw);
      a[4] = static_cast<std::uint8_t>(m.pcmd.gaz);
      put_u32(a + 5, m.pcmd.timestamp_and_seq);
      break;
    case Args::Float: put_f32(a, m.f[0]); break;
    case Args::Float3:
      for (int i = 0; i < 3; ++i) put_f32(a + 4 * i, m.f[i]);
      break;
    case Args::Double: put_f64(a, m.altitude_m); break;
    case Args::Enum: put_u32(a, static_cast<std::uint32_t>(m.flying_state)); break;
    case Args::U8: a[0] = m.battery_percent; break;
  }
  out.size = kHeader + args_size(d.args);
  return out;
}

DecodeResult decode(const std::uint8_t* payload, std::size_t size, Message& out) {
  if (payload == nullptr || size < kHeader) return DecodeResult::Malformed;
  const std::uint16_t command = get_u16(payload + 2);
  const Descriptor* d = nullptr;
  for (const Descriptor& row : kTable) {
    if (row.project == payload[0] && row.klass == payload[1] && row.command == command) {
      d = &row;
      break;
    }
  }
  if (d == nullptr) return DecodeResult::Unknown;
  // Exact size: ARSDK packs arguments with nothing after them.
  if (size != kHeader + args_size(d->args)) return DecodeResult::Malformed;
  const std::uint8_t* a = payload + kHeader;
  Message m;
  m.id = d->id;
  switch (d->args) {
    case Args::None: break;
    case Args::Pcmd:
      m.pcmd.flag = a[0];
      m.pcmd.roll = static_cast<std::int8_t>(a[1]);
      m.pcmd.pitch = static_cast<std::int8_t>(a[2]);
      m.pcmd.yaw = static_cast<std::int8_t>(a[3]);
      m.pcmd.gaz = static_cast<std::int8_t>(a[4]);
      m.pcmd.timestamp_and_seq = get_u32(a + 5);
      break;
    case Args::Float: m.f[0] = get_f32(a); break;
    case Args::Float3:
      for (int i = 0; i < 3; ++i) m.f[i] = get_f32(a + 4 * i);
      break;
    case Args::Double: m.altitude_m = get_f64(a); break;
    case Args::Enum: {
      const std::uint32_t e = get_u32(a);
      if (e > static_cast<std::uint32_t>(FlyingState::EmergencyLanding)) {
        return DecodeResult::Malformed;
      }
      m.flying_state = static_cast<FlyingState>(e);
      break;
    }
    case Args::U8: m.battery_percent = a[0]; break;
  }
  out = m;
  return DecodeResult::Ok;
}

Message make_pcmd(const PcmdArgs& args) {
  Message m;
  m.id = MessageId::Pcmd;
  m.pcmd = args;
  return m;
}

Message make_setting(MessageId id, float value) {
  Message m;
  m.id = id;
  m.f[0] = value;
  return m;
}

Message make_simple(MessageId id) {
  Message m;
  m.id = id;
  return m;
}

}  // namespace dodge::bebop
