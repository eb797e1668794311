#include "ack_buffers.hpp"

namespace dodge::bebop {

const char* to_string(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::Unknown: return "unknown";
    case CommandOutcome::Pending: return "pending";
    case CommandOutcome::Acknowledged: return "acknowledged";
    case CommandOutcome::GaveUp: return "gave_up";
  }
  return "?";
}

std::uint32_t ReliableSender::enqueue(const MessageBytes& message) {
  if (count_ >= kQueueCapacity) return 0;
  Entry& e = queue_[(head_ + count_) % kQueueCapacity];
  e = Entry{};
  e.message = message;
  e.ticket = next_ticket_;
  next_ticket_ += ticket_step_;
  if (next_ticket_ < ticket_step_) next_ticket_ = first_ticket_;  // wrapped; 0 means "not queued"
  ++count_;
  record(e.ticket, CommandOutcome::Pending);
  return e.ticket;
}

bool ReliableSender::poll(std::int64_t now_ms, SequenceCounters& counters, Outgoing& out) {
  while (count_ > 0) {
    Entry& e = queue_[head_];
    if (!e.in_flight) {
      e.in_flight = true;
      e.seq = counters.take(buffer_id_);
      e.deadline_ms = now_ms + policy_.timeout_ms;
      out = Outgoing{e.seq, &e.message, false};
      return true;
    }
    if (now_ms < e.deadline_ms) return false;
    if (policy_.max_retries >= 0 && e.retries >= policy_.max_retries) {
      finish_head(CommandOutcome::GaveUp);
      continue;
    }
    // A retry keeps its sequence number so the drone can drop it if the first copy arrived.
    ++e.retries;
    ++retries_total_;
    e.deadline_ms = now_ms + policy_.timeout_ms;
    out = Outgoing{e.seq, &e.message, true};
    return true;
  }
  return false;
}

bool ReliableSender::on_ack(std::uint8_t seq) {
  if (count_ == 0) return false;
  const Entry& e = queue_[head_];
  if (!e.in_flight || e.seq != seq) return false;
  finish_head(CommandOutcome::Acknowledged);
  return true;
}

CommandOutcome ReliableSender::outcome(std::uint32_t ticket) const {
  const int slot = static_cast<int>((ticket / ticket_step_) % kOutcomeHistory);
  if (ticket == 0 || outcome_ticket_[slot] != ticket) return CommandOutcome::Unknown;
  return outcome_[slot];
}

void ReliableSender::clear() {
  while (count_ > 0) finish_head(CommandOutcome::GaveUp);
}

void ReliableSender::finish_head(CommandOutcome outcome) {
  record(queue_[head_].ticket, outcome);
  if (outcome == CommandOutcome::Acknowledged) ++acknowledged_;
  if (outcome == CommandOutcome::GaveUp) ++gave_up_;
  head_ = (head_ + 1) % kQueueCapacity;
  --count_;
}

void ReliableSender::record(std::uint32_t ticket, CommandOutcome outcome) {
  const int slot = static_cast<int>((ticket / ticket_step_) % kOutcomeHistory);
  outcome_ticket_[slot] = ticket;
  outcome_[slot] = outcome;
}

bool DuplicateFilter::accept(std::uint8_t buffer_id, std::uint8_t seq) {
  if (seen_[buffer_id] && last_[buffer_id] == seq) return false;
  seen_[buffer_id] = true;
  last_[buffer_id] = seq;
  return true;
}

}  // namespace dodge::bebop
