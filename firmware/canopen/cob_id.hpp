// COB-IDs: the CiA 301 predefined connection set for the drives, and the controller
// node's own frames (docs/can.md, docs/walkreach.dbc). One place for every identifier.
#pragma once

#include <cstdint>

namespace walkreach::canopen {

// ---- predefined connection set (CiA 301 7.3.5), function code + node id ----------------
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;       // + node id, 1..127
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kTpdo2Base = 0x280;
inline constexpr std::uint32_t kTpdo3Base = 0x380;
inline constexpr std::uint32_t kTpdo4Base = 0x480;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kRpdo2Base = 0x300;
inline constexpr std::uint32_t kSdoTxBase = 0x580;      // server -> client
inline constexpr std::uint32_t kSdoRxBase = 0x600;      // client -> server
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

inline constexpr std::uint8_t kMaxNodeId = 127;

// The function code of a standard COB-ID: a PDO of a drive node 1..127.
inline constexpr bool is_function(std::uint32_t cob_id, std::uint32_t base) {
  return cob_id > base && cob_id <= base + kMaxNodeId;
}

// Frame accounting of one flushed batch (docs/can.md "Frame accounting"): of `queued`
// frames the kernel took the first `sent`; adds the standard frames of function `base`
// to `taken` or `refused`.
template <typename Frame>
constexpr void count_function(const Frame* frames, int queued, int sent, std::uint32_t base, std::uint64_t& taken,
                              std::uint64_t& refused) {
  for (int i = 0; i < queued; ++i)
    if (!frames[i].extended && is_function(frames[i].id, base)) ++(i < sent ? taken : refused);
}

// ---- the controller node, on the node bus ----------------------------------------------
inline constexpr std::uint8_t kControllerNodeId = 0x10;
inline constexpr std::uint32_t kGoalId = kRpdo1Base + kControllerNodeId;       // 0x210 host -> controller
inline constexpr std::uint32_t kCommandId = kRpdo2Base + kControllerNodeId;    // 0x310 host -> controller
inline constexpr std::uint32_t kStatusId = kTpdo1Base + kControllerNodeId;     // 0x190
inline constexpr std::uint32_t kRejectId = kTpdo2Base + kControllerNodeId;     // 0x290
inline constexpr std::uint32_t kTelemetryId = kTpdo3Base + kControllerNodeId;  // 0x390
inline constexpr std::uint32_t kFlashId = kTpdo4Base + kControllerNodeId;      // 0x490
inline constexpr std::uint32_t kControllerSdoRx = kSdoRxBase + kControllerNodeId;  // 0x610
inline constexpr std::uint32_t kControllerSdoTx = kSdoTxBase + kControllerNodeId;  // 0x590
inline constexpr std::uint32_t kControllerHeartbeat = kHeartbeatBase + kControllerNodeId;  // 0x710

}  // namespace walkreach::canopen
