// The SDO server against the frame sequences of CiA 301 7.2.4 written out by hand
// (expedited and segmented download, expedited upload, aborts, toggle error, timeout), and
// block download with the SDO client, with segments lost and a corrupted CRC.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/sdo_server.hpp"

namespace walkreach::canopen {
namespace {

constexpr std::uint8_t kNode = 0x10;

// A dictionary with one u32 object (0x2000:0) and one domain (0x1F50:1) into a vector.
struct TestDictionary final : SdoObjectDictionary {
  std::uint32_t value = 0x12345678;
  std::vector<std::uint8_t> domain;
  std::uint32_t declared = 0;
  bool ended = false, aborted = false;
  SdoAbort last_abort = SdoAbort::none;
  SdoAbort read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) override {
    if (index != 0x2000 || sub != 0) return SdoAbort::no_object;
    put_u32(data, value);
    size = 4;
    return SdoAbort::none;
  }
  SdoAbort write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) override {
    if (index != 0x2000 || sub != 0) return SdoAbort::no_object;
    if (size != 4) return SdoAbort::length_mismatch;
    value = get_u32(data);
    return SdoAbort::none;
  }
  bool is_domain(std::uint16_t index, std::uint8_t sub) override { return index == 0x1F50 && sub == 1; }
  SdoAbort domain_begin(std::uint16_t, std::uint8_t, std::uint32_t size) override {
    domain.clear();
    declared = size;
    ended = aborted = false;
    return size > 100000 ? SdoAbort::out_of_memory : SdoAbort::none;
  }
  SdoAbort domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) override {
    if (domain.size() < offset + size) domain.resize(offset + size);
    std::memcpy(domain.data() + offset, data, size);
    return SdoAbort::none;
  }
  SdoAbort domain_end(std::uint32_t total) override {
    domain.resize(total);
    ended = true;
    return SdoAbort::none;
  }
  void domain_abort(SdoAbort reason) override {
    aborted = true;
    last_abort = reason;
  }
};

CanFrame req(std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = 0x600 + kNode;
  f.dlc = 8;
  int i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

std::vector<std::uint8_t> bytes_of(const CanFrame& f) { return std::vector<std::uint8_t>(f.data, f.data + 8); }

struct Fixture : ::testing::Test {
  TestDictionary od;
  SdoServer server;
  CanFrame out;
  void SetUp() override { server.init(kNode, &od, 1000000); }
};

TEST(Crc16, ccitt_xmodem_check_value) {
  const char* check = "123456789";
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const std::uint8_t*>(check), 9), 0x31C3);  // CRC-16/XMODEM
}

TEST_F(Fixture, expedited_download_and_upload) {
  // 23 00 20 00 | 78 56 34 12 -> 60 00 20 00
  ASSERT_TRUE(server.on_request(req({0x23, 0x00, 0x20, 0x00, 0xEF, 0xBE, 0xAD, 0xDE}), 0, out));
  EXPECT_EQ(out.id, 0x590u);
  EXPECT_EQ(bytes_of(out), (std::vector<std::uint8_t>{0x60, 0x00, 0x20, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(od.value, 0xDEADBEEFu);
  // 40 00 20 00 -> 43 00 20 00 EF BE AD DE
  ASSERT_TRUE(server.on_request(req({0x40, 0x00, 0x20, 0x00}), 0, out));
  EXPECT_EQ(bytes_of(out), (std::vector<std::uint8_t>{0x43, 0x00, 0x20, 0x00, 0xEF, 0xBE, 0xAD, 0xDE}));
  // unknown object -> abort 06020000
  ASSERT_TRUE(server.on_request(req({0x40, 0x00, 0x30, 0x00}), 0, out));
  EXPECT_EQ(bytes_of(out), (std::vector<std::uint8_t>{0x80, 0x00, 0x30, 0x00, 0x00, 0x00, 0x02, 0x06}));
}

TEST_F(Fixture, segmented_download_with_toggle_and_size) {
  // initiate: 21 50 1F 01 | size 10
  ASSERT_TRUE(server.on_request(req({0x21, 0x50, 0x1F, 0x01, 10, 0, 0, 0}), 0, out));
  EXPECT_EQ(out.data[0], 0x60);
  // segment 1: t=0, n=0, c=0: 00 | 7 bytes -> 20
  ASSERT_TRUE(server.on_request(req({0x00, 1, 2, 3, 4, 5, 6, 7}), 1, out));
  EXPECT_EQ(out.data[0], 0x20);
  // segment 2: t=1, n=4 (3 bytes), c=1: 1 100 1 = 0x19 -> 30
  ASSERT_TRUE(server.on_request(req({0x19, 8, 9, 10, 0, 0, 0, 0}), 2, out));
  EXPECT_EQ(out.data[0], 0x30);
  EXPECT_TRUE(od.ended);
  EXPECT_EQ(od.domain, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_FALSE(server.busy());
}

TEST_F(Fixture, segmented_toggle_error_aborts_and_tells_the_domain) {
  ASSERT_TRUE(server.on_request(req({0x21, 0x50, 0x1F, 0x01, 14, 0, 0, 0}), 0, out));
  ASSERT_TRUE(server.on_request(req({0x10, 1, 2, 3, 4, 5, 6, 7}), 1, out));  // t=1 first: wrong
  EXPECT_EQ(out.data[0], 0x80);
  EXPECT_EQ(get_u32(out.data + 4), 0x05030000u);
  EXPECT_TRUE(od.aborted);
  EXPECT_FALSE(server.busy());
}

TEST_F(Fixture, stalled_transfer_times_out_with_abort_05040000) {
  ASSERT_TRUE(server.on_request(req({0x21, 0x50, 0x1F, 0x01, 14, 0, 0, 0}), 0, out));
  EXPECT_FALSE(server.process(1000000, out));
  ASSERT_TRUE(server.process(1000001, out));
  EXPECT_EQ(out.data[0], 0x80);
  EXPECT_EQ(get_u32(out.data + 4), 0x05040000u);
  EXPECT_TRUE(od.aborted);
  EXPECT_EQ(od.last_abort, SdoAbort::timeout);
}

TEST_F(Fixture, client_abort_stops_the_transfer_without_a_reply) {
  ASSERT_TRUE(server.on_request(req({0x21, 0x50, 0x1F, 0x01, 14, 0, 0, 0}), 0, out));
  EXPECT_FALSE(server.on_request(req({0x80, 0x50, 0x1F, 0x01, 0x00, 0x00, 0x04, 0x05}), 1, out));
  EXPECT_TRUE(od.aborted);
  EXPECT_FALSE(server.busy());
}

TEST_F(Fixture, wrong_dlc_and_unknown_command_are_aborted) {
  CanFrame shortf = req({0x40, 0x00, 0x20});
  shortf.dlc = 3;
  ASSERT_TRUE(server.on_request(shortf, 0, out));
  EXPECT_EQ(out.data[0], 0x80);
  ASSERT_TRUE(server.on_request(req({0xE0, 0, 0, 0}), 0, out));
  EXPECT_EQ(get_u32(out.data + 4), 0x05040001u);
}

// Runs a block download through client and server; `drop` says which client frames to
// lose (by index in the order sent); `corrupt_crc` flips the CRC of the end frame.
SdoBlockDownload::State run_block(Fixture& fx, const std::vector<std::uint8_t>& data, std::vector<int> drop,
                                  bool corrupt_crc) {
  SdoBlockDownload client;
  CanFrame first;
  client.start(kNode, 0x1F50, 1, data.data(), static_cast<std::uint32_t>(data.size()), first);
  std::vector<CanFrame> to_server = {first};
  int sent_index = 0;
  for (int round = 0; round < 10000 && !to_server.empty(); ++round) {
    std::vector<CanFrame> to_client;
    for (CanFrame f : to_server) {
      const int idx = sent_index++;
      bool lost = false;
      for (int d : drop) lost |= d == idx;
      if (lost) continue;
      if (corrupt_crc && (f.data[0] & 0xE3) == 0xC1) f.data[1] ^= 0xFF;
      CanFrame r;
      if (fx.server.on_request(f, 0, r)) to_client.push_back(r);
    }
    to_server.clear();
    for (const CanFrame& r : to_client) {
      CanFrame out[128];
      const int n = client.on_response(r, out, 128);
      for (int i = 0; i < n; ++i) to_server.push_back(out[i]);
    }
  }
  return client.state();
}

TEST_F(Fixture, block_download_delivers_every_byte_with_crc) {
  std::vector<std::uint8_t> data(5000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7 + 3);
  EXPECT_EQ(run_block(*this, data, {}, false), SdoBlockDownload::State::done);
  EXPECT_TRUE(od.ended);
  EXPECT_EQ(od.domain, data);
}

TEST_F(Fixture, block_download_recovers_from_lost_segments) {
  std::vector<std::uint8_t> data(3000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i ^ 0x5A);
  // frame 0 is the initiate; lose segments 5 and 60 of the first sub-block
  EXPECT_EQ(run_block(*this, data, {5, 60}, false), SdoBlockDownload::State::done);
  EXPECT_EQ(od.domain, data);
}

TEST_F(Fixture, block_download_with_a_bad_crc_is_aborted) {
  std::vector<std::uint8_t> data(1000, 0x11);
  EXPECT_EQ(run_block(*this, data, {}, true), SdoBlockDownload::State::aborted);
  EXPECT_FALSE(od.ended);
  EXPECT_TRUE(od.aborted);
  EXPECT_EQ(server.last_abort(), SdoAbort::crc_error);
}

TEST_F(Fixture, block_sizes_that_end_on_a_segment_boundary) {
  for (std::size_t n : {1u, 6u, 7u, 8u, 889u, 890u}) {
    std::vector<std::uint8_t> data(n, static_cast<std::uint8_t>(n));
    EXPECT_EQ(run_block(*this, data, {}, false), SdoBlockDownload::State::done) << n;
    EXPECT_EQ(od.domain, data) << n;
  }
}

}  // namespace
}  // namespace walkreach::canopen
