#include "rt/shm_region.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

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

}  // namespace
}  // namespace tandem::rt
