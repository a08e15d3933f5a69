#include "firmware/canopen/controller_node.hpp"

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/nmt.hpp"

namespace walkreach::canopen {

void ControllerNode::configure(const ControllerNodeConfig& config, std::uint64_t now_us) {
  config_ = config;
  tokens_ = config_.goal_burst;
  tokens_at_us_ = now_us;
  next_status_us_ = next_telemetry_us_ = next_flash_us_ = next_heartbeat_us_ = now_us;
  status_due_ = flash_due_ = true;
  reject_due_ = false;
  reject_total_ = goals_accepted_ = frames_received_ = 0;
}

void ControllerNode::reject(RejectReason reason, const CanFrame& frame, std::uint16_t sequence) {
  if (reject_total_ < 0xFFFFFFFFu) ++reject_total_;
  last_reject_.reason = reason;
  last_reject_.dlc = frame.dlc;
  last_reject_.can_id = static_cast<std::uint16_t>(frame.id & 0xFFFFu);
  last_reject_.sequence = sequence;
  last_reject_.total = reject_total_ > 0xFFFFu ? 0xFFFF : static_cast<std::uint16_t>(reject_total_);
  reject_due_ = true;
}

void ControllerNode::report_verdict(RejectReason reason, const CanFrame& frame, std::uint16_t sequence) {
  if (reason == RejectReason::accepted) {
    if (frame.id == kGoalId) ++goals_accepted_;
    status_due_ = true;
    return;
  }
  reject(reason, frame, sequence);
}

NodeAction ControllerNode::on_frame(const CanFrame& f, std::uint64_t now_us) {
  ++frames_received_;
  NodeAction action;
  if (f.extended || f.remote) {
    reject(RejectReason::not_data, f);
    return action;
  }
  if (f.id == kGoalId) {
    hal::Goal goal;
    const FrameStatus s = decode_goal(f, goal);
    if (s != FrameStatus::ok) {
      reject(s == FrameStatus::wrong_dlc ? RejectReason::wrong_dlc : RejectReason::bad_argument, f);
      return action;
    }
    // Token bucket: goal_rate_per_s sustained, goal_burst back to back.
    if (now_us > tokens_at_us_) {
      tokens_ += static_cast<double>(now_us - tokens_at_us_) * 1e-6 * config_.goal_rate_per_s;
      if (tokens_ > config_.goal_burst) tokens_ = config_.goal_burst;
    }
    tokens_at_us_ = now_us;
    if (tokens_ < 1.0) {
      reject(RejectReason::rate_limited, f, goal.sequence);
      return action;
    }
    tokens_ -= 1.0;
    action.kind = NodeAction::Kind::goal;
    action.goal = goal;
    return action;
  }
  if (f.id == kCommandId) {
    const FrameStatus s = decode_command(f, action.command, action.argument);
    if (s == FrameStatus::wrong_dlc) reject(RejectReason::wrong_dlc, f);
    else if (s != FrameStatus::ok) reject(RejectReason::unknown_command, f);
    else action.kind = NodeAction::Kind::command;
    return action;
  }
  if (f.id == kControllerSdoRx) {
    if (f.dlc != 8) {
      reject(RejectReason::wrong_dlc, f);
      return action;
    }
    action.kind = NodeAction::Kind::sdo;
    return action;
  }
  if (f.id == kNmtId) {
    NmtCommand c;
    std::uint8_t node;
    if (decode_nmt(f, c, node) != FrameStatus::ok) reject(RejectReason::wrong_dlc, f);
    else if (node == 0 || node == kControllerNodeId) action.kind = NodeAction::Kind::nmt, action.argument =
        static_cast<std::uint8_t>(c);
    return action;
  }
  reject(RejectReason::unknown_id, f);
  return action;
}

int ControllerNode::process(std::uint64_t now_us, const NodeStatus& status, const NodeTelemetry& telemetry,
                            const FlashReport& flash, CanFrame* out, int max) {
  int n = 0;
  if (n < max && (status_due_ || now_us >= next_status_us_)) {
    NodeStatus s = status;
    s.counter = status_counter_++;
    out[n++] = encode_status(s);
    status_due_ = false;
    next_status_us_ = now_us + config_.status_period_us;
  }
  if (n < max && reject_due_) {
    out[n++] = encode_reject(last_reject_);
    reject_due_ = false;
  }
  if (n < max && now_us >= next_telemetry_us_) {
    out[n++] = encode_telemetry(telemetry);
    next_telemetry_us_ = now_us + config_.telemetry_period_us;
  }
  if (n < max && (flash_due_ || now_us >= next_flash_us_)) {
    out[n++] = encode_flash(flash);
    flash_due_ = false;
    next_flash_us_ = now_us + config_.flash_period_us;
  }
  if (n < max && now_us >= next_heartbeat_us_) {
    out[n++] = encode_heartbeat(kControllerNodeId, NmtState::operational);
    next_heartbeat_us_ = now_us + config_.heartbeat_period_us;
  }
  return n;
}

}  // namespace walkreach::canopen
