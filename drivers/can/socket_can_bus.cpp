#include "drivers/can/socket_can_bus.hpp"
#include "error/error.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "drivers/can/error_frame.hpp"
#include "rt/periodic_clock.hpp"

namespace tandem::drivers {

static_assert(can_err::kCrtl == CAN_ERR_CRTL && can_err::kProt == CAN_ERR_PROT &&
                  can_err::kBusOff == CAN_ERR_BUSOFF && can_err::kRestarted == CAN_ERR_RESTARTED &&
                  can_err::kCnt == CAN_ERR_CNT && can_err::kCrtlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
                  can_err::kCrtlActive == CAN_ERR_CRTL_ACTIVE &&
                  can_err::kProtLocCrcSeq == CAN_ERR_PROT_LOC_CRC_SEQ,
              "error_frame.hpp must mirror linux/can/error.h");

struct SocketCanBus::Slot {
  canfd_frame frame;
  iovec iov;
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))> control;
};

namespace {

[[noreturn]] void fail(const std::string& ifname, const char* step) {
  throw IoError("socketcan " + ifname + ": " + step + ": " + std::strerror(errno));
}

std::int64_t clock_ns(clockid_t c) noexcept {
  timespec t{};
  clock_gettime(c, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void to_wire(const CanFrame& f, canfd_frame& w, bool& fd) noexcept {
  std::memset(&w, 0, sizeof w);
  w.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  fd = f.fd;
  const std::uint8_t max = f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  const std::uint8_t len = std::min(f.len, max);
  // FD lengths must be valid DLC lengths; pad with zeros like the kernel.
  w.len = f.fd ? dlc_to_len(fd_len_to_dlc(len), true) : len;
  w.flags = static_cast<std::uint8_t>(f.fd && f.brs ? CANFD_BRS : 0);
  std::memcpy(w.data, f.data.data(), len);
}

void from_wire(const canfd_frame& w, std::size_t bytes, CanFrame& f) noexcept {
  f = CanFrame{};
  f.error = (w.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (w.can_id & CAN_EFF_FLAG) != 0;
  f.id = f.error ? (w.can_id & CAN_ERR_MASK)
                 : (f.extended ? (w.can_id & CAN_EFF_MASK) : (w.can_id & CAN_SFF_MASK));
  f.fd = bytes == CANFD_MTU;
  f.brs = f.fd && (w.flags & CANFD_BRS) != 0;
  f.len = std::min<std::uint8_t>(w.len, f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
  std::memcpy(f.data.data(), w.data, f.len);
}

}  // namespace

CanStatus classify_send_errno(int err) noexcept {
  switch (err) {
    case ENOBUFS:
    case EAGAIN:
      return CanStatus::kTxQueueFull;
    case ENETDOWN:
    case ENETUNREACH:
      return CanStatus::kBusOff;
    default:
      return CanStatus::kIoError;
  }
}

void apply_error_frame(const CanFrame& f, BusHealth& h) noexcept {
  if (!f.error) return;
  ++h.error_frames;
  if ((f.id & can_err::kCnt) != 0) {
    h.tx_error_count = f.data[6];
    h.rx_error_count = f.data[7];
  }
  if ((f.id & can_err::kBusOff) != 0) {
    if (h.state != BusState::kBusOff) ++h.bus_off_count;
    h.state = BusState::kBusOff;
    return;
  }
  if ((f.id & can_err::kRestarted) != 0) h.state = BusState::kErrorActive;
  if ((f.id & can_err::kCrtl) != 0) {
    const std::uint8_t d = f.data[1];
    if ((d & (can_err::kCrtlTxPassive | can_err::kCrtlRxPassive)) != 0)
      h.state = BusState::kErrorPassive;
    else if ((d & can_err::kCrtlActive) != 0)
      h.state = BusState::kErrorActive;
    if ((d & can_err::kCrtlRxOverflow) != 0) ++h.rx_overruns;
  }
}

SocketCanBus::SocketCanBus(SocketCanConfig config)
    : config_(std::move(config)), slots_(kBatch), msgs_(kBatch) {}

SocketCanBus::~SocketCanBus() {
  cleanup();
}

void SocketCanBus::cleanup() noexcept {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

void SocketCanBus::configure() {
  const std::string& ifn = config_.interface;
  if (ifn.empty() || ifn.size() >= IFNAMSIZ) {
    throw IoError("socketcan: bad interface name '" + ifn + "'");
  }
  cleanup();
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(ifn, "socket(PF_CAN) (kernel without CAN support? see scripts/vcan-vm)");
  auto setopt = [&](int level, int name, const void* v, socklen_t n, const char* step) {
    if (setsockopt(fd_, level, name, v, n) != 0) {
      const int e = errno;
      cleanup();
      errno = e;
      fail(ifn, step);
    }
  };
  const int on = 1;
  setopt(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on, "CAN_RAW_FD_FRAMES");
  std::vector<can_filter> filters;
  for (const CanFilter& f : config_.filters) {
    const bool ext = f.id > CAN_SFF_MASK || f.mask > CAN_SFF_MASK;
    can_filter k{};
    k.can_id = ext ? (f.id | CAN_EFF_FLAG) : f.id;
    // Match the frame format too, so a standard filter does not pass an
    // extended frame with the same low bits.
    k.can_mask = (f.mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    filters.push_back(k);
  }
  if (!config_.filters.empty()) {
    setopt(SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
           static_cast<socklen_t>(filters.size() * sizeof(can_filter)), "CAN_RAW_FILTER");
  }
  const can_err_mask_t err_mask = config_.receive_errors ? CAN_ERR_MASK : 0;
  setopt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask, "CAN_RAW_ERR_FILTER");
  setopt(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS");
  setopt(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL");
  if (config_.receive_buffer_bytes > 0) {
    setopt(SOL_SOCKET, SO_RCVBUF, &config_.receive_buffer_bytes, sizeof config_.receive_buffer_bytes,
           "SO_RCVBUF");
  }
  const unsigned index = if_nametoindex(ifn.c_str());
  if (index == 0) {
    const int e = errno;
    cleanup();
    errno = e;
    fail(ifn, "no such interface");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    cleanup();
    errno = e;
    fail(ifn, "bind");
  }
  health_ = BusHealth{};
  last_drop_count_ = 0;
}

CanStatus SocketCanBus::send(std::span<const CanFrame> frames, std::size_t& sent) noexcept {
  sent = 0;
  if (fd_ < 0) return CanStatus::kNotActive;
  if (health_.state == BusState::kBusOff) return CanStatus::kBusOff;
  while (sent < frames.size()) {
    const std::size_t n = std::min(kBatch, frames.size() - sent);
    for (std::size_t i = 0; i < n; ++i) {
      bool fd = false;
      to_wire(frames[sent + i], slots_[i].frame, fd);
      slots_[i].iov = {&slots_[i].frame, fd ? CANFD_MTU : CAN_MTU};
      msgs_[i] = mmsghdr{};
      msgs_[i].msg_hdr.msg_iov = &slots_[i].iov;
      msgs_[i].msg_hdr.msg_iovlen = 1;
    }
    const int rc = sendmmsg(fd_, msgs_.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (rc < 0) {
      last_errno_ = errno;
      const CanStatus s = classify_send_errno(last_errno_);
      if (s == CanStatus::kTxQueueFull) health_.tx_queue_full += frames.size() - sent;
      if (last_errno_ == ENETDOWN) health_.link_down = true;
      return s;
    }
    health_.link_down = false;
    sent += static_cast<std::size_t>(rc);
    if (static_cast<std::size_t>(rc) < n) {  // the queue filled part-way
      health_.tx_queue_full += frames.size() - sent;
      return CanStatus::kTxQueueFull;
    }
  }
  return CanStatus::kOk;
}

CanStatus SocketCanBus::receive(std::span<CanFrame> out, std::size_t& received) noexcept {
  received = 0;
  if (fd_ < 0) return CanStatus::kNotActive;
  while (received < out.size()) {
    const std::size_t n = std::min(kBatch, out.size() - received);
    for (std::size_t i = 0; i < n; ++i) {
      slots_[i].iov = {&slots_[i].frame, sizeof(canfd_frame)};
      msgs_[i] = mmsghdr{};
      msgs_[i].msg_hdr.msg_iov = &slots_[i].iov;
      msgs_[i].msg_hdr.msg_iovlen = 1;
      msgs_[i].msg_hdr.msg_control = slots_[i].control.data();
      msgs_[i].msg_hdr.msg_controllen = slots_[i].control.size();
    }
    const int rc = recvmmsg(fd_, msgs_.data(), static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
    if (rc < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return CanStatus::kOk;
      last_errno_ = errno;
      if (last_errno_ == ENETDOWN) {
        health_.link_down = true;
        return CanStatus::kBusOff;
      }
      return CanStatus::kIoError;
    }
    // Kernel stamps are CLOCK_REALTIME; the cycle works on CLOCK_MONOTONIC.
    const std::int64_t rt_to_mono = rt::monotonic_ns() - clock_ns(CLOCK_REALTIME);
    for (int i = 0; i < rc; ++i) {
      CanFrame& f = out[received];
      from_wire(slots_[static_cast<std::size_t>(i)].frame, msgs_[static_cast<std::size_t>(i)].msg_len, f);
      f.stamp_ns = rt::monotonic_ns();
      msghdr& h = msgs_[static_cast<std::size_t>(i)].msg_hdr;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
          timespec t{};
          std::memcpy(&t, CMSG_DATA(c), sizeof t);
          f.stamp_ns = static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec + rt_to_mono;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          health_.rx_overruns += drops - last_drop_count_;  // the kernel's counter is cumulative
          last_drop_count_ = drops;
        }
      }
      if (f.error) apply_error_frame(f, health_);
      if (f.error && !config_.receive_errors) continue;
      ++received;
    }
    if (static_cast<std::size_t>(rc) < n) break;
  }
  return CanStatus::kOk;
}

}  // namespace tandem::drivers
