#include "rt/shm_region.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "rt/spsc_ring.hpp"

namespace tandem::rt {
namespace {

struct PayloadV1 {
  std::uint64_t a;
  std::uint64_t b;
};
constexpr ShmLayout kV1{"test.payload", 1, sizeof(PayloadV1)};

std::string unique_name(const char* what) {
  return "/tandem-test-" + std::to_string(::getpid()) + "-" + what;
}

TEST(ShmRegion, OwnerAndPeerShareThePayload) {
  const std::string name = unique_name("share");
  ShmRegion owner = ShmRegion::create(name, kV1);
  EXPECT_EQ(owner.stale_pid(), 0);
  owner.construct<PayloadV1>()->a = 42;
  owner.publish();
  owner.beat();
  ShmRegion peer = ShmRegion::attach(name, kV1);
  EXPECT_EQ(peer.as<PayloadV1>()->a, 42u);
  EXPECT_EQ(peer.header().writer_pid, ::getpid());
  EXPECT_EQ(peer.header().heartbeat.load(), 1u);
  peer.as<PayloadV1>()->b = 7;
  EXPECT_EQ(owner.as<PayloadV1>()->b, 7u);
}

// Issue 16: tandem-side mapped tandem-rt's telemetry read-write, headers,
// timing and histogram bin widths included. A peer that only reads maps it
// read-only but for the one word it writes (the ring's consumer index, on
// its own page): a write elsewhere is a SIGSEGV in the peer, not a change
// the owner sees.
struct RingPayload {
  SpscRing<std::uint64_t, 8, kPageSize> ring;
  std::uint64_t setting;  ///< the owner's, e.g. a bin width
};
constexpr ShmLayout kRing{"test.ring", 1, sizeof(RingPayload)};

TEST(ShmRegion, APeerMapsAllButItsOwnWordReadOnly) {
  const std::string name = unique_name("ro");
  ShmRegion owner = ShmRegion::create(name, kRing);
  auto* p = owner.construct<RingPayload>();
  p->setting = 1000;
  ASSERT_EQ(p->ring.push(5), PushResult::kOk);
  owner.publish();
  ShmRegion peer = ShmRegion::attach(name, kRing);
  auto* q = peer.as<RingPayload>();
  peer.make_read_only_except(q->ring.consumer_index(), sizeof(std::uint64_t));
  std::uint64_t got = 0;
  ASSERT_TRUE(q->ring.pop(got)) << "the consumer index stays writable";
  EXPECT_EQ(got, 5u);
  EXPECT_EQ(p->ring.size(), 0u);
  EXPECT_EQ(q->setting, 1000u) << "and everything stays readable";
  EXPECT_DEATH({ q->setting = 0; }, "") << "a write to the owner's part faults in the peer";
  EXPECT_DEATH({ peer.header().heartbeat.store(9); }, "") << "the header too";
  EXPECT_EQ(p->setting, 1000u);
  EXPECT_THROW(peer.make_read_only_except(&got, sizeof got), ShmError) << "a range outside the region";
}

TEST(ShmRegion, LayoutMismatchNamesBothLayouts) {
  const std::string name = unique_name("mismatch");
  ShmRegion owner = ShmRegion::create(name, kV1);
  owner.construct<PayloadV1>();
  owner.publish();
  const ShmLayout v2{"test.payload", 2, sizeof(PayloadV1) + 8};
  try {
    (void)ShmRegion::attach(name, v2);
    FAIL() << "attach to another layout must fail";
  } catch (const ShmError& e) {
    EXPECT_EQ(e.shm_kind(), ShmErrorKind::kLayoutMismatch);
    EXPECT_EQ(std::string(e.what()),
              "shm " + name +
                  ": layout mismatch: region holds \"test.payload\" v1 (payload 16 B), "
                  "this program expects \"test.payload\" v2 (payload 24 B)");
  }
  const ShmLayout other{"test.other", 1, sizeof(PayloadV1)};
  EXPECT_THROW((void)ShmRegion::attach(name, other), ShmError) << "same size, other name";
}

TEST(ShmRegion, MissingRegion) {
  try {
    (void)ShmRegion::attach(unique_name("absent"), kV1);
    FAIL();
  } catch (const ShmError& e) {
    EXPECT_EQ(e.shm_kind(), ShmErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("no such region"), std::string::npos);
  }
}

TEST(ShmRegion, StaleRegionOfADeadWriterIsDetectedAndRecreated) {
  const std::string name = unique_name("stale");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A writer that dies without cleaning up: _exit skips the destructor.
    ShmRegion r = ShmRegion::create(name, kV1);
    r.construct<PayloadV1>();
    r.publish();
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  try {
    (void)ShmRegion::attach(name, kV1);
    FAIL() << "a peer must not attach to a dead writer's region";
  } catch (const ShmError& e) {
    EXPECT_EQ(e.shm_kind(), ShmErrorKind::kStale);
    EXPECT_EQ(std::string(e.what()),
              "shm " + name + ": stale region: writer pid " + std::to_string(child) + " is not running");
  }
  ShmRegion fresh = ShmRegion::create(name, kV1);
  EXPECT_EQ(fresh.stale_pid(), child);
  EXPECT_EQ(fresh.header().writer_pid, ::getpid());
  fresh.construct<PayloadV1>();
  fresh.publish();
  EXPECT_NO_THROW((void)ShmRegion::attach(name, kV1));
}

TEST(ShmRegion, LiveWriterIsNotReplaced) {
  const std::string name = unique_name("live");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ShmRegion r = ShmRegion::create(name, kV1);
    r.publish();
    const char c = 'x';
    (void)!::write(ready[1], &c, 1);
    ::pause();  // killed by the parent
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  try {
    (void)ShmRegion::create(name, kV1);
    ADD_FAILURE() << "a running writer's region must not be taken over";
  } catch (const ShmError& e) {
    EXPECT_EQ(e.shm_kind(), ShmErrorKind::kInUse);
    EXPECT_EQ(std::string(e.what()),
              "shm " + name + ": in use by running writer pid " + std::to_string(child));
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  ShmRegion after = ShmRegion::create(name, kV1);  // now stale: recreated
  EXPECT_EQ(after.stale_pid(), child);
}

// Issue 16: the regions were created 0660 under the process umask (0666
// under umask 0) and attached with no owner check.
TEST(ShmRegion, CreatedOwnerOnlyWhateverTheUmask) {
  const std::string name = unique_name("mode");
  const mode_t old = ::umask(0);
  ShmRegion owner = ShmRegion::create(name, kV1);
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat(("/dev/shm" + name).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(st.st_uid, ::geteuid());
}

std::string attach_error(const std::string& name) {
  try {
    (void)ShmRegion::attach(name, kV1);
  } catch (const ShmError& e) {
    return e.what();
  }
  return "";
}

TEST(ShmRegion, APeerRefusesARegionOpenToOthersOrOwnedByAnotherUser) {
  const std::string name = unique_name("perm");
  ShmRegion owner = ShmRegion::create(name, kV1);
  owner.construct<PayloadV1>();
  owner.publish();
  const std::string path = "/dev/shm" + name;
  ASSERT_EQ(::chmod(path.c_str(), 0660), 0);  // opened up to the group
  const std::string e = attach_error(name);
  EXPECT_NE(e.find("refusing to attach: owned by uid " + std::to_string(::geteuid()) + " with mode 0660"),
            std::string::npos)
      << e;
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  EXPECT_EQ(attach_error(name), "");
  if (::geteuid() != 0) return;                       // chown needs root (CI and scripts/test run as root)
  ASSERT_EQ(::chown(path.c_str(), 65534, 65534), 0);  // planted by another user (nobody)
  const std::string planted = attach_error(name);
  EXPECT_NE(planted.find("owned by uid 65534 with mode 0600; expected uid 0"), std::string::npos) << planted;
}

// A region of another user that this uid cannot remove (/dev/shm is
// sticky): a clear error naming its owner, not "File exists".
TEST(ShmRegion, ARegionOfAnotherUserIsNamedWhenItBlocksTheStart) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to run as two other users";
  const std::string name = unique_name("foreign");
  const auto as_user = [](uid_t uid, const auto& body) {
    int out[2];
    if (::pipe(out) != 0) return std::string("pipe failed");
    const pid_t child = ::fork();
    if (child == 0) {
      ::close(out[0]);
      if (::setgid(uid) != 0 || ::setuid(uid) != 0) ::_exit(3);
      const std::string text = body();
      (void)!::write(out[1], text.data(), text.size());
      ::_exit(0);
    }
    ::close(out[1]);
    std::string text;
    char buf[512];
    ssize_t n = 0;
    while ((n = ::read(out[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
    ::close(out[0]);
    ::waitpid(child, nullptr, 0);
    return text;
  };
  EXPECT_EQ(as_user(65534,
                    [&] {
                      const int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
                      return std::string(fd >= 0 ? "planted" : "not planted");
                    }),
            "planted");
  const std::string e = as_user(65533, [&] {
    try {
      (void)ShmRegion::create(name, kV1);
    } catch (const ShmError& err) {
      return std::string(err.what());
    }
    return std::string("created");
  });
  EXPECT_NE(e.find("exists and cannot be replaced by uid 65533 (owned by uid 65534, mode 0600)"),
            std::string::npos)
      << e;
  EXPECT_NO_THROW((void)ShmRegion::create(name, kV1)) << "root may replace it";
}

}  // namespace
}  // namespace tandem::rt
