#pragma once
// The discovery handshake's JSON (BEBOP_PROTOCOL.md section 1): the request dodge sends over TCP
// and a strict parser for the drone's reply. The reply arrives from the network, so the parser
// accepts only one well-formed JSON object, bounded in size and nesting, and reads nothing
// past the bytes it is given.
#include <cstddef>
#include <cstdint>

namespace dodge::bebop {

inline constexpr std::size_t kMaxDiscoveryReply = 4096;

// Writes `{"controller_type":"computer","controller_name":"<name>","d2c_port":<port>}` into
// out (NUL-terminated). Returns the length without the NUL, or 0 when it does not fit or the
// name holds a character that would need escaping.
std::size_t write_discovery_request(const char* controller_name, std::uint16_t d2c_port, char* out,
                                    std::size_t capacity);

struct DiscoveryReply {
  long status = -1;      // 0 = accepted
  long c2d_port = -1;    // UDP port of the drone's receiver; -1 when absent
};

enum class DiscoveryError : std::uint8_t {
  None = 0,
  NotJson,         // not one well-formed JSON object
  TooDeep,         // nesting beyond the parser's bound
  MissingStatus,   // no integer "status"
  BadPort,         // accepted but "c2d_port" is absent or outside 1..65535
};
const char* to_string(DiscoveryError error);

// Parses text[0, size) (a trailing NUL and whitespace are allowed). A refusal (status != 0) is
// not a parse error: it returns None with reply.status set.
DiscoveryError parse_discovery_reply(const char* text, std::size_t size, DiscoveryReply& reply);

// The general form: reads one JSON object and stores its top-level integer members named in
// names[0, count) (found[i] says which were there). The drone's side uses it for d2c_port.
DiscoveryError parse_json_integers(const char* text, std::size_t size, const char* const* names,
                                   long* values, bool* found, int count);

}  // namespace dodge::bebop
