#pragma once
// POSIX shared-memory region (shm_open + mmap) with a self-describing header:
// magic, layout name + version, sizes, writer pid and a heartbeat. The owner
// (tandem-rt) creates it; a peer (tandem-side) attaches. Attaching to another
// layout or size is an error naming both layouts; a region left behind by a
// dead owner is detected (and recreated by the next owner).
//
// create()/attach() run before the RT thread starts and throw ShmError;
// beat() and payload() are RT-safe.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "error/error.hpp"

namespace tandem::rt {

/// Every region is created with exactly this mode (umask notwithstanding)
/// and attached only when it has it and this process's uid owns it.
inline constexpr unsigned kShmMode = 0600;
inline constexpr std::uint64_t kShmMagic = 0x4853'4D45'444E'4154ULL;  // "TANDEMSH" little-endian

/// What a program expects to find in a region.
struct ShmLayout {
  std::string_view name;  ///< e.g. "tandem.telemetry" (at most 31 chars)
  std::uint32_t version = 0;
  std::size_t payload_size = 0;
};

struct ShmHeader {
  std::uint64_t magic;
  char layout_name[32];
  std::uint32_t layout_version;
  std::uint32_t header_size;
  std::uint64_t payload_size;
  std::int32_t writer_pid;
  std::atomic<std::uint32_t> ready;      ///< 1 once the owner has initialised the payload
  std::atomic<std::uint64_t> heartbeat;  ///< incremented by the owner every cycle
};

enum class ShmErrorKind { kSystem, kNotFound, kLayoutMismatch, kStale, kInUse };

class ShmError : public Error {
 public:
  ShmError(ShmErrorKind kind, const std::string& what) : Error(ErrorKind::kShm, what), kind_(kind) {}
  /// Which shared-memory failure (Error::kind() is ErrorKind::kShm for all).
  [[nodiscard]] ShmErrorKind shm_kind() const noexcept { return kind_; }

 private:
  ShmErrorKind kind_;
};

/// "name" v3 (payload 1234 B): how messages name a layout.
[[nodiscard]] std::string describe(const ShmLayout& layout);

class ShmRegion {
 public:
  /// Owner side. Creates `shm_name` (e.g. "/tandem-romeo-telemetry") for
  /// `layout`, zero-filled and prefaulted; the caller then constructs the
  /// payload (construct<T>()) and calls publish(). An existing region whose
  /// writer is dead is unlinked and recreated (stale_pid() tells whose).
  /// @throws ShmError kInUse if a live process owns it, kSystem on OS errors.
  static ShmRegion create(const std::string& shm_name, const ShmLayout& layout);

  /// Peer side. @throws ShmError kNotFound, kLayoutMismatch (both layouts
  /// named), kStale (writer dead), kSystem.
  static ShmRegion attach(const std::string& shm_name, const ShmLayout& layout);

  ShmRegion(ShmRegion&& other) noexcept;
  ShmRegion& operator=(ShmRegion&&) = delete;
  ShmRegion(const ShmRegion&) = delete;
  ShmRegion& operator=(const ShmRegion&) = delete;
  /// Unmaps; the owner also unlinks the name.
  ~ShmRegion();

  template <typename T>
  T* construct() {
    static_assert(std::is_standard_layout_v<T>);
    if (sizeof(T) != header().payload_size)
      throw ShmError(ShmErrorKind::kSystem, "shm: payload type size mismatch");
    return new (payload()) T();
  }
  template <typename T>
  [[nodiscard]] T* as() noexcept {
    return std::launder(static_cast<T*>(payload()));
  }

  /// Owner: marks the payload initialised (peers may attach from now on).
  void publish() noexcept { header().ready.store(1, std::memory_order_release); }
  /// Owner: one heartbeat. RT-safe.
  void beat() noexcept {
    auto& hb = header().heartbeat;
    hb.store(hb.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  [[nodiscard]] ShmHeader& header() noexcept { return *static_cast<ShmHeader*>(base_); }
  [[nodiscard]] void* payload() noexcept;
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// Pid of the dead writer whose region create() replaced (0: none).
  [[nodiscard]] int stale_pid() const noexcept { return stale_pid_; }
  /// Whether the writer recorded in the header is still running.
  [[nodiscard]] bool writer_alive() noexcept;
  /// Peer: maps the whole region read-only but the pages of
  /// [writable, writable + bytes), which must lie in it: a peer that only
  /// reads a region (most of it) cannot write it, by mistake or otherwise.
  /// @throws ShmError kSystem (mprotect failed, or the range is outside).
  void make_read_only_except(const void* writable, std::size_t bytes);

 private:
  ShmRegion(std::string name, void* base, std::size_t size, bool owner, int stale_pid) noexcept
      : name_(std::move(name)), base_(base), size_(size), owner_(owner), stale_pid_(stale_pid) {}

  std::string name_;
  void* base_ = nullptr;
  std::size_t size_ = 0;
  bool owner_ = false;
  int stale_pid_ = 0;
};

/// Header size rounded to a page; the payload starts there, page-aligned
/// (layouts align parts of it to pages: make_read_only_except).
[[nodiscard]] constexpr std::size_t shm_header_size() noexcept {
  return (sizeof(ShmHeader) + 4095) / 4096 * 4096;
}

}  // namespace tandem::rt
