#include "discovery_json.hpp"

#include <cstdio>
#include <cstring>

namespace dodge::bebop {
namespace {

struct IntegerFields {
  const char* const* names;
  long* values;
  bool* found;
  int count;
};

constexpr int kMaxDepth = 8;

// A recursive-descent reader over [p, end). Every step checks the bound first.
class JsonReader {
 public:
  JsonReader(const char* p, const char* end) : p_(p), end_(end) {}

  void skip_ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
  }
  bool at_end() const { return p_ >= end_; }
  bool peek(char c) const { return p_ < end_ && *p_ == c; }
  bool eat(char c) {
    skip_ws();
    if (!peek(c)) return false;
    ++p_;
    return true;
  }
  bool too_deep() const { return too_deep_; }

  // Reads a string into key (truncated to capacity - 1, always NUL-terminated).
  bool string(char* key, std::size_t capacity) {
    skip_ws();
    if (!peek('"')) return false;
    ++p_;
    std::size_t n = 0;
    while (p_ < end_) {
      char c = *p_++;
      if (c == '"') {
        if (key != nullptr) key[n] = '\0';
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c == '\\') {
        if (p_ >= end_) return false;
        const char e = *p_++;
        if (e == 'u') {
          for (int i = 0; i < 4; ++i) {
            if (p_ >= end_ || !is_hex(*p_)) return false;
            ++p_;
          }
          c = '?';
        } else if (std::strchr("\"\\/bfnrt", e) != nullptr && e != '\0') {
          c = e;
        } else {
          return false;
        }
      }
      if (key != nullptr && n + 1 < capacity) key[n++] = c;
    }
    return false;
  }

  // Reads a JSON number; sets is_integer/integer when it is a plain integer that fits a long.
  bool number(bool& is_integer, long& integer) {
    skip_ws();
    const char* start = p_;
    if (peek('-')) ++p_;
    if (p_ >= end_ || !is_digit(*p_)) return false;
    if (*p_ == '0') {
      ++p_;
    } else {
      while (p_ < end_ && is_digit(*p_)) ++p_;
    }
    is_integer = true;
    if (peek('.')) {
      is_integer = false;
      ++p_;
      if (p_ >= end_ || !is_digit(*p_)) return false;
      while (p_ < end_ && is_digit(*p_)) ++p_;
    }
    if (peek('e') || peek('E')) {
      is_integer = false;
      ++p_;
      if (peek('+') || peek('-')) ++p_;
      if (p_ >= end_ || !is_digit(*p_)) return false;
      while (p_ < end_ && is_digit(*p_)) ++p_;
    }
    if (is_integer) {
      const std::size_t digits = static_cast<std::size_t>(p_ - start);
      if (digits > 12) {  // far beyond any status or port: not an integer we use
        is_integer = false;
      } else {
        long v = 0;
        const char* q = start;
        const bool negative = *q == '-';
        if (negative) ++q;
        for (; q < p_; ++q) v = v * 10 + (*q - '0');
        integer = negative ? -v : v;
      }
    }
    return true;
  }

  bool literal(const char* word) {
    skip_ws();
    const std::size_t n = std::strlen(word);
    if (static_cast<std::size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0) return false;
    p_ += n;
    return true;
  }

  // Any value, skipped. depth counts the containers around it.
  bool value(int depth) {
    skip_ws();
    if (p_ >= end_) return false;
    bool is_int = false;
    long ignored = 0;
    switch (*p_) {
      case '{': return object(depth + 1, nullptr);
      case '[': return array(depth + 1);
      case '"': return string(nullptr, 0);
      case 't': return literal("true");
      case 'f': return literal("false");
      case 'n': return literal("null");
      default: return number(is_int, ignored);
    }
  }

  bool array(int depth) {
    if (depth > kMaxDepth) {
      too_deep_ = true;
      return false;
    }
    if (!eat('[')) return false;
    if (eat(']')) return true;
    do {
      if (!value(depth)) return false;
    } while (eat(','));
    return eat(']');
  }

  // An object; at depth 1 the integer members named in wanted are stored in it.
  bool object(int depth, IntegerFields* wanted) {
    if (depth > kMaxDepth) {
      too_deep_ = true;
      return false;
    }
    if (!eat('{')) return false;
    if (eat('}')) return true;
    do {
      char key[32];
      if (!string(key, sizeof key)) return false;
      if (!eat(':')) return false;
      skip_ws();
      int field = -1;
      for (int i = 0; wanted != nullptr && i < wanted->count; ++i) {
        if (std::strcmp(key, wanted->names[i]) == 0) field = i;
      }
      if (field >= 0 && p_ < end_ && (*p_ == '-' || is_digit(*p_))) {
        bool is_int = false;
        long v = 0;
        if (!number(is_int, v)) return false;
        if (is_int) {
          wanted->values[field] = v;
          wanted->found[field] = true;
        }
      } else if (!value(depth)) {
        return false;
      }
    } while (eat(','));
    return eat('}');
  }

 private:
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }
  static bool is_hex(char c) {
    return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  }

  const char* p_;
  const char* end_;
  bool too_deep_ = false;
};

}  // namespace

const char* to_string(DiscoveryError error) {
  switch (error) {
    case DiscoveryError::None: return "none";
    case DiscoveryError::NotJson: return "reply is not one JSON object";
    case DiscoveryError::TooDeep: return "reply nests too deeply";
    case DiscoveryError::MissingStatus: return "reply has no integer \"status\"";
    case DiscoveryError::BadPort: return "reply has no valid \"c2d_port\" (1..65535)";
  }
  return "?";
}

std::size_t write_discovery_request(const char* controller_name, std::uint16_t d2c_port, char* out,
                                    std::size_t capacity) {
  if (controller_name == nullptr || out == nullptr) return 0;
  for (const char* c = controller_name; *c != '\0'; ++c) {
    if (*c == '"' || *c == '\\' || static_cast<unsigned char>(*c) < 0x20) return 0;
  }
  const int n = std::snprintf(out, capacity,
                              "{\"controller_type\":\"computer\",\"controller_name\":\"%s\","
                              "\"d2c_port\":%u}",
                              controller_name, static_cast<unsigned>(d2c_port));
  if (n < 0 || static_cast<std::size_t>(n) >= capacity) return 0;
  return static_cast<std::size_t>(n);
}

DiscoveryError parse_json_integers(const char* text, std::size_t size, const char* const* names,
                                   long* values, bool* found, int count) {
  if (text == nullptr || size > kMaxDiscoveryReply) return DiscoveryError::NotJson;
  for (int i = 0; i < count; ++i) found[i] = false;
  // The drone ends its reply with a NUL: the JSON is what comes before the first one.
  const void* nul = std::memchr(text, '\0', size);
  const char* end = nul != nullptr ? static_cast<const char*>(nul) : text + size;
  JsonReader reader(text, end);
  IntegerFields wanted{names, values, found, count};
  if (!reader.object(1, &wanted)) {
    return reader.too_deep() ? DiscoveryError::TooDeep : DiscoveryError::NotJson;
  }
  reader.skip_ws();
  return reader.at_end() ? DiscoveryError::None : DiscoveryError::NotJson;
}

DiscoveryError parse_discovery_reply(const char* text, std::size_t size, DiscoveryReply& reply) {
  static const char* const kNames[2] = {"status", "c2d_port"};
  long values[2] = {-1, -1};
  bool found[2] = {false, false};
  const DiscoveryError e = parse_json_integers(text, size, kNames, values, found, 2);
  if (e != DiscoveryError::None) return e;
  if (!found[0]) return DiscoveryError::MissingStatus;
  if (values[0] == 0 && (!found[1] || values[1] < 1 || values[1] > 65535)) {
    return DiscoveryError::BadPort;
  }
  reply.status = values[0];
  reply.c2d_port = found[1] ? values[1] : -1;
  return DiscoveryError::None;
}

}  // namespace dodge::bebop
