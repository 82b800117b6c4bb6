#include "drivers/ft_sensor/ft_codec.hpp"

#include <algorithm>
#include <cstdlib>

namespace tandem::drivers {
namespace {

void put_channel(CanFrame& f, std::size_t at, std::int32_t v, std::uint8_t bytes) noexcept {
  const std::int32_t clamped = bytes == 2 ? std::clamp<std::int32_t>(v, -32768, 32767) : v;
  const auto u = static_cast<std::uint32_t>(clamped);
  for (std::uint8_t b = 0; b < bytes; ++b)
    f.data[at + b] = static_cast<std::uint8_t>((u >> (8U * b)) & 0xFFU);
}

std::int32_t get_channel(const CanFrame& f, std::size_t at, std::uint8_t bytes) noexcept {
  std::uint32_t u = 0;
  for (std::uint8_t b = 0; b < bytes; ++b) u |= std::uint32_t{f.data[at + b]} << (8U * b);
  if (bytes == 2) return static_cast<std::int16_t>(static_cast<std::uint16_t>(u));
  return static_cast<std::int32_t>(u);
}

CanFrame frame_for(const FtSensorConfig& c, std::uint32_t id) noexcept {
  CanFrame f;
  f.id = id;
  f.extended = id > 0x7FF;
  f.len = ft_frame_len(c);
  f.fd = f.len > 8;
  f.brs = f.fd;
  return f;
}

}  // namespace

void encode_ft_sample(const FtSensorConfig& c, const std::array<std::int32_t, 6>& raw, std::uint8_t sequence,
                      std::uint8_t status, CanFrame& a, CanFrame& b) noexcept {
  a = frame_for(c, c.cob_id_a);
  b = frame_for(c, c.cob_id_b);
  const std::uint8_t w = c.channel_bytes;
  for (std::size_t i = 0; i < 3; ++i) {
    put_channel(a, i * w, raw[i], w);
    put_channel(b, i * w, raw[3 + i], w);
  }
  a.data[3U * w] = sequence;
  a.data[3U * w + 1] = status;
  b.data[3U * w] = sequence;
  b.data[3U * w + 1] = status;
}

bool FtSensor::on_frame(const CanFrame& f) noexcept {
  if (f.error || (f.id != config_.cob_id_a && f.id != config_.cob_id_b)) return false;
  const std::uint8_t w = config_.channel_bytes;
  if (f.len < ft_frame_len(config_)) return true;  // ours but malformed: ignored, the sample goes stale
  const std::uint8_t seq = f.data[3U * w];
  const std::uint8_t status = f.data[3U * w + 1];
  if (f.id == config_.cob_id_a) {
    for (std::size_t i = 0; i < 3; ++i) pending_a_[i] = get_channel(f, i * w, w);
    seq_a_ = seq;
    status_a_ = status;
    have_a_ = true;
    return true;
  }
  if (!have_a_ || seq != seq_a_) return true;  // B without its A: a frame was lost
  for (std::size_t i = 0; i < 3; ++i) {
    raw_[i] = pending_a_[i];
    raw_[3 + i] = get_channel(f, i * w, w);
  }
  status_ = static_cast<std::uint8_t>(status | status_a_);
  sequence_ = seq;
  have_a_ = false;
  have_sample_ = true;
  new_sample_ = true;
  fresh_ = true;
  return true;
}

void FtSensor::end_cycle() noexcept {
  if (new_sample_) {
    cycles_without_ = 0;
  } else if (cycles_without_ < 0xFFFFFFFFU) {
    ++cycles_without_;
  }
  new_sample_ = false;
}

FtSample FtSensor::sample() const noexcept {
  FtSample s;
  s.sequence = sequence_;
  s.stale = !have_sample_ || cycles_without_ >= config_.stale_cycles;
  s.fault = (status_ & ft_status::kFault) != 0;
  s.saturated = (status_ & ft_status::kSaturated) != 0;
  for (std::size_t i = 0; i < 6; ++i) {
    if (std::abs(static_cast<std::int64_t>(raw_[i])) >= config_.saturation_counts) s.saturated = true;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    s.force_sensor_N[i] = static_cast<double>(std::int64_t{raw_[i]} - bias_[i]) / config_.counts_per_N;
    s.torque_sensor_Nm[i] =
        static_cast<double>(std::int64_t{raw_[3 + i]} - bias_[3 + i]) / config_.counts_per_Nm;
  }
  return s;
}

CanFrame FtSensor::encode_tare_command() const noexcept {
  CanFrame f;
  f.id = config_.cob_id_command;
  f.extended = f.id > 0x7FF;
  f.len = 1;
  f.data[0] = 0x01;
  return f;
}

}  // namespace tandem::drivers
