#pragma once
// The bookkeeping of ARSDK3's buffers (BEBOP_PROTOCOL.md section 2), free of sockets and clocks
// so it is tested with injected time: 8-bit sequence numbers per buffer, the stop-and-wait
// sender of an acknowledged buffer (one frame in flight, retried on a timeout), and the
// receiver's filter that drops repeated sequence numbers.
#include <array>
#include <cstddef>
#include <cstdint>

#include "commands.hpp"

namespace dodge::bebop {

// One 8-bit counter per buffer id, wrapping 255 -> 0.
class SequenceCounters {
 public:
  std::uint8_t take(std::uint8_t buffer_id) { return next_[buffer_id]++; }
  std::uint8_t peek(std::uint8_t buffer_id) const { return next_[buffer_id]; }
  void set(std::uint8_t buffer_id, std::uint8_t next) { next_[buffer_id] = next; }

 private:
  std::array<std::uint8_t, 256> next_{};
};

struct RetryPolicy {
  std::int64_t timeout_ms = 150;
  int max_retries = 5;  // resends after the first send; negative: until acknowledged
};

enum class CommandOutcome : std::uint8_t { Unknown, Pending, Acknowledged, GaveUp };
const char* to_string(CommandOutcome outcome);

// Stop-and-wait sender of one acknowledged buffer (11 or 12). Commands queue behind the one in
// flight, in order. Fixed capacity: enqueue() fails when the queue is full rather than allocate.
class ReliableSender {
 public:
  static constexpr int kQueueCapacity = 16;
  static constexpr int kOutcomeHistory = 256;  // tickets whose outcome can still be asked

  // Tickets are first_ticket, first_ticket + ticket_step, ...: two senders with the same step
  // and different first tickets never hand out the same ticket.
  ReliableSender(std::uint8_t buffer_id, RetryPolicy policy, std::uint32_t first_ticket = 1,
                 std::uint32_t ticket_step = 1)
      : buffer_id_(buffer_id),
        policy_(policy),
        next_ticket_(first_ticket),
        first_ticket_(first_ticket),
        ticket_step_(ticket_step) {}

  // Queues a command; returns its ticket (> 0), or 0 when the queue is full.
  std::uint32_t enqueue(const MessageBytes& message);

  struct Outgoing {
    std::uint8_t seq = 0;
    const MessageBytes* message = nullptr;
    bool is_retry = false;
  };
  // At time now_ms: true with the frame to put on the wire when the head command is new or its
  // acknowledgement timed out. A head whose retries are spent is dropped as GaveUp first.
  bool poll(std::int64_t now_ms, SequenceCounters& counters, Outgoing& out);
  // An ACK for seq arrived. Returns true when it acknowledged the frame in flight.
  bool on_ack(std::uint8_t seq);

  CommandOutcome outcome(std::uint32_t ticket) const;
  int queued() const { return count_; }
  std::uint8_t buffer_id() const { return buffer_id_; }
  std::uint32_t acknowledged_count() const { return acknowledged_; }
  std::uint32_t gave_up_count() const { return gave_up_; }
  std::uint32_t retry_count() const { return retries_total_; }
  // Drops everything queued (e.g. after link loss), marking it GaveUp.
  void clear();

 private:
  struct Entry {
    MessageBytes message;
    std::uint32_t ticket = 0;
    bool in_flight = false;
    std::uint8_t seq = 0;
    int retries = 0;
    std::int64_t deadline_ms = 0;
  };
  void finish_head(CommandOutcome outcome);
  void record(std::uint32_t ticket, CommandOutcome outcome);

  std::uint8_t buffer_id_;
  RetryPolicy policy_;
  std::array<Entry, kQueueCapacity> queue_{};
  int head_ = 0;
  int count_ = 0;
  std::uint32_t next_ticket_;
  std::uint32_t first_ticket_;
  std::uint32_t ticket_step_;
  std::array<std::uint32_t, kOutcomeHistory> outcome_ticket_{};
  std::array<CommandOutcome, kOutcomeHistory> outcome_{};
  std::uint32_t acknowledged_ = 0;
  std::uint32_t gave_up_ = 0;
  std::uint32_t retries_total_ = 0;
};

// Receiver side of an acknowledged buffer: every frame is acknowledged, but a frame whose
// sequence number repeats the last one accepted on its buffer is a retry and is dropped.
class DuplicateFilter {
 public:
  bool accept(std::uint8_t buffer_id, std::uint8_t seq);
  void reset() { seen_.fill(false); }

 private:
  std::array<bool, 256> seen_{};
  std::array<std::uint8_t, 256> last_{};
};

}  // namespace dodge::bebop
