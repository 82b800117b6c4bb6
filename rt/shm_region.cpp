#include "rt/shm_region.hpp"

#include "rt/str_cat.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace tandem::rt {
namespace {

std::string sys_error(const std::string& what, const std::string& name) {
  return str_cat({"shm ", name, ": ", what, ": ", std::strerror(errno)});
}

bool pid_alive(int pid) noexcept {
  if (pid <= 0) return false;
  return ::kill(pid, 0) == 0 || errno == EPERM;
}

std::string layout_name_of(const ShmHeader& h) {
  return std::string(h.layout_name, ::strnlen(h.layout_name, sizeof h.layout_name));
}

/// Maps `size` bytes of an open shm fd; closes the fd.
void* map_fd(int fd, std::size_t size, const std::string& name) {
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int err = errno;
  ::close(fd);
  if (p == MAP_FAILED) {
    errno = err;
    throw ShmError(ShmErrorKind::kSystem, sys_error("mmap", name));
  }
  return p;
}

/// Pid recorded in an existing region, or 0 if it has no valid header.
int existing_writer(const std::string& name) {
  const int fd = ::shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) return 0;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < sizeof(ShmHeader)) {
    ::close(fd);
    return 0;
  }
  void* p = ::mmap(nullptr, sizeof(ShmHeader), PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) return 0;
  const auto* h = static_cast<const ShmHeader*>(p);
  const int pid = h->magic == kShmMagic ? h->writer_pid : -1;
  ::munmap(p, sizeof(ShmHeader));
  return pid;
}

/// "0660": the permission bits, in octal.
std::string mode_string(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

/// "owned by uid 1000, mode 0600" for an existing region ("" when it cannot be read).
std::string owner_of(const std::string& name) {
  struct stat st {};
  const std::string path = "/dev/shm" + name;
  if (::stat(path.c_str(), &st) != 0) return "owner unknown";
  return str_cat({"owned by uid ", std::to_string(st.st_uid), ", mode ", mode_string(st.st_mode)});
}

}  // namespace

std::string describe(const ShmLayout& layout) {
  return str_cat({"\"", layout.name, "\" v", std::to_string(layout.version), " (payload ",
                  std::to_string(layout.payload_size), " B)"});
}

ShmRegion ShmRegion::create(const std::string& shm_name, const ShmLayout& layout) {
  if (layout.name.size() >= sizeof(ShmHeader::layout_name)) {
    throw ShmError(ShmErrorKind::kSystem, str_cat({"shm ", shm_name, ": layout name too long"}));
  }
  int stale = 0;
  int fd = ::shm_open(shm_name.c_str(), O_RDWR | O_CREAT | O_EXCL, kShmMode);
  if (fd < 0 && errno == EEXIST) {
    const int pid = existing_writer(shm_name);
    if (pid != ::getpid() && pid_alive(pid)) {
      throw ShmError(ShmErrorKind::kInUse,
                     str_cat({"shm ", shm_name, ": in use by running writer pid ", std::to_string(pid)}));
    }
    stale = pid != 0 ? pid : -1;  // -1: a region without a valid header
    ::shm_unlink(shm_name.c_str());
    fd = ::shm_open(shm_name.c_str(), O_RDWR | O_CREAT | O_EXCL, kShmMode);
  }
  if (fd < 0 && errno == EEXIST) {
    // Still there: not ours to remove (/dev/shm is sticky), e.g. created by another user.
    throw ShmError(
        ShmErrorKind::kSystem,
        str_cat({"shm ", shm_name, ": exists and cannot be replaced by uid ", std::to_string(::geteuid()),
                 " (", owner_of(shm_name), "); remove /dev/shm", shm_name, " as its owner or root"}));
  }
  if (fd < 0) throw ShmError(ShmErrorKind::kSystem, sys_error("shm_open(create)", shm_name));
  // Exactly owner read/write, whatever the umask: every other process of
  // another uid is kept out (the gains mailbox is what the RT thread obeys).
  if (::fchmod(fd, kShmMode) != 0) {
    const int err = errno;
    ::close(fd);
    ::shm_unlink(shm_name.c_str());
    errno = err;
    throw ShmError(ShmErrorKind::kSystem, sys_error("fchmod", shm_name));
  }
  const std::size_t size = shm_header_size() + layout.payload_size;
  if (::ftruncate(fd, static_cast<off_t>(size)) != 0) {
    const int err = errno;
    ::close(fd);
    ::shm_unlink(shm_name.c_str());
    errno = err;
    throw ShmError(ShmErrorKind::kSystem, sys_error("ftruncate", shm_name));
  }
  void* base = map_fd(fd, size, shm_name);
  std::memset(base, 0, size);  // prefault every page before the RT thread runs
  auto* h = new (base) ShmHeader{};
  h->magic = kShmMagic;
  std::memcpy(h->layout_name, layout.name.data(), layout.name.size());
  h->layout_version = layout.version;
  h->header_size = static_cast<std::uint32_t>(shm_header_size());
  h->payload_size = layout.payload_size;
  h->writer_pid = ::getpid();
  return ShmRegion(shm_name, base, size, true, stale);
}

ShmRegion ShmRegion::attach(const std::string& shm_name, const ShmLayout& layout) {
  const int fd = ::shm_open(shm_name.c_str(), O_RDWR, 0);
  if (fd < 0) {
    if (errno == ENOENT)
      throw ShmError(ShmErrorKind::kNotFound,
                     str_cat({"shm ", shm_name, ": no such region (is tandem-rt running?)"}));
    throw ShmError(ShmErrorKind::kSystem, sys_error("shm_open(attach)", shm_name));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw ShmError(ShmErrorKind::kSystem, sys_error("fstat", shm_name));
  }
  // Only a region tandem-rt of this uid created (mode 0600): one planted
  // by someone else, or opened up to a group, could feed this peer anything.
  if (st.st_uid != ::geteuid() || (st.st_mode & 07777) != kShmMode) {
    ::close(fd);
    throw ShmError(
        ShmErrorKind::kSystem,
        str_cat({"shm ", shm_name, ": refusing to attach: owned by uid ", std::to_string(st.st_uid),
                 " with mode ", mode_string(st.st_mode), "; expected uid ", std::to_string(::geteuid()),
                 " (this process) and mode 0600, as tandem-rt creates it"}));
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < sizeof(ShmHeader)) {
    ::close(fd);
    throw ShmError(ShmErrorKind::kLayoutMismatch,
                   str_cat({"shm ", shm_name, ": layout mismatch: region is ", std::to_string(size),
                            " B, too small for a header; expected ", describe(layout)}));
  }
  void* base = map_fd(fd, size, shm_name);
  ShmRegion region(shm_name, base, size, false, 0);
  const ShmHeader& h = region.header();
  const std::string found_name = h.magic == kShmMagic ? layout_name_of(h) : std::string("<no tandem header>");
  const ShmLayout found{found_name, h.layout_version, static_cast<std::size_t>(h.payload_size)};
  if (h.magic != kShmMagic || found_name != layout.name || h.layout_version != layout.version ||
      h.payload_size != layout.payload_size || h.header_size != shm_header_size() ||
      size != shm_header_size() + layout.payload_size) {
    throw ShmError(ShmErrorKind::kLayoutMismatch,
                   str_cat({"shm ", shm_name, ": layout mismatch: region holds ", describe(found),
                            ", this program expects ", describe(layout)}));
  }
  if (!region.writer_alive()) {
    throw ShmError(ShmErrorKind::kStale, str_cat({"shm ", shm_name, ": stale region: writer pid ",
                                                  std::to_string(h.writer_pid), " is not running"}));
  }
  if (h.ready.load(std::memory_order_acquire) != 1) {
    throw ShmError(ShmErrorKind::kNotFound,
                   str_cat({"shm ", shm_name, ": writer pid ", std::to_string(h.writer_pid),
                            " has not finished initialising the region"}));
  }
  return region;
}

ShmRegion::ShmRegion(ShmRegion&& o) noexcept
    : name_(std::move(o.name_)), base_(o.base_), size_(o.size_), owner_(o.owner_), stale_pid_(o.stale_pid_) {
  o.base_ = nullptr;
  o.owner_ = false;
}

ShmRegion::~ShmRegion() {
  if (base_ == nullptr) return;
  if (owner_) {
    header().ready.store(0, std::memory_order_release);
    ::shm_unlink(name_.c_str());
  }
  ::munmap(base_, size_);
}

void ShmRegion::make_read_only_except(const void* writable, std::size_t bytes) {
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto base = reinterpret_cast<std::uintptr_t>(base_);
  const auto from = reinterpret_cast<std::uintptr_t>(writable);
  if (base_ == nullptr || from < base || from + bytes > base + size_ || bytes == 0)
    throw ShmError(ShmErrorKind::kSystem, str_cat({"shm ", name_, ": writable range outside the region"}));
  const std::uintptr_t lo = from / page * page;
  const std::uintptr_t hi = (from + bytes + page - 1) / page * page;
  if (::mprotect(base_, size_, PROT_READ) != 0 ||
      ::mprotect(reinterpret_cast<void*>(lo), std::min<std::uintptr_t>(hi, base + size_) - lo,
                 PROT_READ | PROT_WRITE) != 0)
    throw ShmError(ShmErrorKind::kSystem, sys_error("mprotect", name_));
}

void* ShmRegion::payload() noexcept {
  return static_cast<char*>(base_) + shm_header_size();
}

bool ShmRegion::writer_alive() noexcept {
  return pid_alive(header().writer_pid);
}

}  // namespace tandem::rt
