#pragma once
// Seeds of fuzz_moteus_reply.cpp in its input format ([source u8] then frame
// records, can_input.hpp): the moteus documentation's and the research
// notes' replies, replies and commands from the real encoders, and
// hand-built subframes the encoders never emit (varuint counts, multi-byte
// registers, int32 values, error subframes, NaN codes).
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "drivers/can/frame.hpp"
#include "drivers/motor/moteus_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace tandem::fuzz {

inline void moteus_seeds(const std::function<void(const std::string& target, const std::string& seed,
                                                  const std::vector<std::uint8_t>& bytes)>& save) {
  using drivers::CanFrame;
  using drivers::MoteusState;
  const auto frame = [](std::uint32_t id, std::initializer_list<std::uint8_t> payload) {
    CanFrame f;
    f.id = id;
    f.extended = id > 0x7FFU;
    f.fd = true;
    f.brs = true;
    for (const std::uint8_t b : payload) f.data[f.len++] = b;
    // NOP padding to a valid FD length, as the drives send it
    const std::uint8_t padded = drivers::dlc_to_len(drivers::fd_len_to_dlc(f.len), true);
    while (f.len < padded) f.data[f.len++] = 0x50;
    return f;
  };
  std::vector<std::uint8_t> b;

  b = {0};  // host 0: the replies of can.md (servo 1) and of the notes, section 2.9
  write_frame(b, frame(0x100, {0x24, 0x04, 0x00, 0x0a, 0x00, 0x50, 0x00, 0x00, 0x01, 0x70, 0xff, 0x23, 0x0d,
                               0x18, 0x14, 0x00}));
  write_frame(b, frame(0x100, {0x24, 0x04, 0x00, 0x0a, 0x00, 0xc4, 0x09, 0x30, 0xf8, 0x94, 0x00, 0x21, 0x0f,
                               0x00, 0x50, 0x50}));
  // and can.md's request, which the drive end decodes
  write_frame(b, frame(0x8001, {0x01, 0x00, 0x0a, 0x07, 0x20, 0x60, 0x00, 0x20, 0x01, 0x50, 0xff, 0x14, 0x04,
                                0x00, 0x13, 0x0d}));
  save("moteus_reply", "doc_examples", b);

  b = {3};  // host 3: six servos' full replies, then partial ones
  for (std::uint8_t servo = 1; servo <= 6; ++servo) {
    MoteusState s;
    s.has = MoteusState::kHasMode | MoteusState::kHasPosition | MoteusState::kHasVelocity |
            MoteusState::kHasTorque | MoteusState::kHasFault;
    s.mode = servo == 6 ? drivers::moteus_mode::kFault : drivers::moteus_mode::kPosition;
    s.fault = servo == 6 ? 33 : 0;
    s.position_rev = 0.5 * servo - 1.0;
    s.velocity_rev_s = -0.25 * servo;
    s.torque_Nm = 1.5 * servo;
    write_frame(b, drivers::encode_moteus_reply(servo, 3, s));
  }
  MoteusState partial;
  partial.has = MoteusState::kHasMode | MoteusState::kHasTorque;
  partial.mode = drivers::moteus_mode::kTimeout;
  partial.torque_Nm = -4.0;
  write_frame(b, drivers::encode_moteus_reply(2, 3, partial));
  partial.has = MoteusState::kHasPosition | MoteusState::kHasVelocity | MoteusState::kHasFault;
  partial.position_rev = 12.75;
  partial.velocity_rev_s = 3.0;
  partial.fault = 99;                                           // a limit indication, not a fault
  write_frame(b, drivers::encode_moteus_reply(9, 3, partial));  // an extended id
  save("moteus_reply", "encoded_replies", b);

  b = {0};  // host 0's commands: run and stop, with and without the query
  for (const bool run : {true, false}) {
    for (const bool query : {true, false}) {
      drivers::MoteusCommand c;
      c.run = run;
      c.ff_torque_Nm = -2.5;
      c.watchdog_s = 0.05;
      c.query = query;
      write_frame(b, drivers::encode_moteus_command(0, 1, c));
    }
  }
  save("moteus_reply", "commands", b);

  b = {5};  // host 5: what the encoders never write
  const std::uint32_t id = drivers::moteus_reply_id(4, 5);
  // int8 with a varuint count; a float at 0x100 (two-byte register); position at register 1 spelled `81 00`
  write_frame(b, frame(id, {0x20, 0x04, 0x00, 0x0a, 0x05, 0xfb, 0x03, 0x2d, 0x80, 0x02, 0x00,
                            0x00, 0x80, 0x3f, 0x2d, 0x81, 0x00, 0x00, 0x00, 0x80, 0x3f}));
  // int32 x3 with a two-byte count, a write error, NOPs between subframes, int16 fault
  write_frame(b, frame(id, {0x28, 0x83, 0x00, 0x01, 0xa0, 0x86, 0x01, 0x00, 0xb0, 0x3c, 0xff, 0xff, 0xd0,
                            0x07, 0x00, 0x00, 0x30, 0x22, 0x01, 0x50, 0x50, 0x25, 0x0f, 0x21, 0x00}));
  // NaN codes (int16 position, int8 mode) and a float NaN torque; a five-byte varuint register
  write_frame(b, frame(id, {0x26, 0x01, 0x00, 0x80, 0x70, 0xff, 0x21, 0x00, 0x80, 0x2d, 0x03,
                            0x00, 0x00, 0xc0, 0x7f, 0x21, 0x80, 0x80, 0x80, 0x80, 0x00, 0x0c}));
  // a read error alone (refused: no reply), and a classical 8-byte reply
  write_frame(b, frame(id, {0x31, 0x80, 0x02, 0x05}));
  CanFrame classic = frame(id, {0x21, 0x00, 0x0a, 0x22, 0x0e, 0x14, 0x00, 0x50});
  classic.fd = false;
  classic.brs = false;
  write_frame(b, classic);
  // a request with integer writes (int16 watchdog, int8 kp scale, int32 kd scale) and read ranges
  write_frame(b, frame(drivers::moteus_request_id(5, 4, true),
                       {0x01, 0x00, 0x0a, 0x05, 0x27, 0x32, 0x00, 0x01, 0x23, 0x7f, 0x09, 0x24, 0x01,
                        0x00, 0x00, 0x80, 0x05, 0x22, 0x00, 0x80, 0x1c, 0x05, 0x02, 0x13, 0x0d}));
  save("moteus_reply", "hand_built", b);
}

}  // namespace tandem::fuzz
