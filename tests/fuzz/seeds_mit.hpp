#pragma once
// Seeds of fuzz_mit_reply.cpp, in its input format: the five ranges (f64),
// then frame records (can_input.hpp) built by the real encoders. For
// make_seeds.cpp: mit_seeds(save) writes corpus/mit_reply/<seed>.bin.
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "drivers/can/frame.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace tandem::fuzz {

namespace mit_seed_detail {

inline void f64(std::vector<std::uint8_t>& b, double d) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &d, sizeof bits);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFFU));
}

inline void ranges(std::vector<std::uint8_t>& b, const drivers::MitRanges& r) {
  f64(b, r.p_max_rad);
  f64(b, r.v_max_rad_s);
  f64(b, r.kp_max_Nm_rad);
  f64(b, r.kd_max_Nms_rad);
  f64(b, r.t_max_Nm);
}

inline drivers::MitReply reply(std::uint8_t id, double p_rad, double v_rad_s, double t_Nm, std::uint8_t len,
                               std::uint8_t extra6 = 0, std::uint8_t error = 0) {
  drivers::MitReply r;
  r.drive_id = id;
  r.p_rad = p_rad;
  r.v_rad_s = v_rad_s;
  r.t_Nm = t_Nm;
  r.len = len;
  r.extra6 = extra6;
  r.error = error;
  return r;
}

}  // namespace mit_seed_detail

inline void mit_seeds(const std::function<void(const std::string& target, const std::string& seed,
                                               const std::vector<std::uint8_t>& bytes)>& save) {
  namespace d = mit_seed_detail;
  using drivers::CanFrame;
  using drivers::MitCommand;
  using drivers::MitRanges;
  using drivers::MitSpecial;
  std::vector<std::uint8_t> b;

  // AK80-9 (issue 19, section 1.8): the worked reply in its three lengths.
  const MitRanges ak80_9{12.5, 50.0, 500.0, 5.0, 18.0};
  d::ranges(b, ak80_9);
  write_frame(b, drivers::encode_mit_reply(0, ak80_9, d::reply(1, -0.5, 2.0, -3.0, 6)));
  write_frame(b, drivers::encode_mit_reply(0, ak80_9, d::reply(1, -0.5, 2.0, -3.0, 7, 0x9C)));
  write_frame(b, drivers::encode_mit_reply(0, ak80_9, d::reply(1, -0.5, 2.0, -3.0, 8, 30, 0)));
  write_frame(b, drivers::encode_mit_reply(0, ak80_9, d::reply(2, 12.5, -50.0, 18.0, 8, 85, 1)));
  save("mit_reply", "ak80_9_replies", b);

  // Commands, the special frames and a command at the top of every range
  // (the one that would pack as a special frame).
  b.clear();
  d::ranges(b, ak80_9);
  write_frame(b, drivers::encode_mit_special(1, MitSpecial::kEnterMotorMode));
  write_frame(b, drivers::encode_mit_command(1, ak80_9, MitCommand{1.0, 0.0, 20.0, 0.5, 1.5}));
  write_frame(b, drivers::encode_mit_command(1, ak80_9, MitCommand{-12.5, -50.0, 0.0, 0.0, -18.0}));
  write_frame(b, drivers::encode_mit_command(1, ak80_9, MitCommand{12.5, 50.0, 500.0, 5.0, 17.983}));
  write_frame(b, drivers::encode_mit_special(1, MitSpecial::kSetZero));
  write_frame(b, drivers::encode_mit_special(1, MitSpecial::kExitMotorMode));
  save("mit_reply", "ak80_9_commands", b);

  // AK80-64 ranges (small velocity, large torque) and the frames the
  // decoders must refuse: short, FD, extended id, error.
  b.clear();
  const MitRanges ak80_64{12.5, 8.0, 500.0, 5.0, 144.0};
  d::ranges(b, ak80_64);
  CanFrame f = drivers::encode_mit_reply(0, ak80_64, d::reply(3, 3.0, -7.9, 100.0, 8, 40, 0));
  write_frame(b, f);
  CanFrame shorter = f;
  shorter.len = 5;
  write_frame(b, shorter);
  CanFrame fd = f;
  fd.fd = true;
  write_frame(b, fd);
  CanFrame ext = f;
  ext.extended = true;
  ext.id = 0x10000000U;
  write_frame(b, ext);
  CanFrame err = f;
  err.error = true;
  write_frame(b, err);
  save("mit_reply", "ak80_64_refused", b);

  // NaN ranges (the harness's defaults) and a command of NaNs in their place.
  b.clear();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d::ranges(b, MitRanges{nan, nan, nan, nan, nan});
  write_frame(b, drivers::encode_mit_reply(0, MitRanges{}, d::reply(1, 0.0, 0.0, 0.0, 7, 200)));
  save("mit_reply", "nan_ranges", b);
}

}  // namespace tandem::fuzz
