// LcmBus over LCM's in-process provider ("memq://"), Publisher<T>, and the log RateLimiter.
#include "arm_lcm/lcm_bus.hpp"

#include <arm/joint_state_t.hpp>
#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <future>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"

namespace arm {
namespace {

using Bytes = std::vector<uint8_t>;

struct Received {
  std::vector<Bytes> messages;
  std::vector<int64_t> recv_utimes;
  LcmBus::Handler handler() {
    return [this](const uint8_t* data, size_t size, int64_t recv_utime) {
      messages.emplace_back(data, data + size);
      recv_utimes.push_back(recv_utime);
    };
  }
};

Bytes bytesOf(const std::string& text) { return Bytes(text.begin(), text.end()); }

bool publishText(LcmBus& bus, const std::string& channel, const std::string& text) {
  return bus.publish(channel, text.data(), text.size());
}

bool readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 0) == 1 && (p.revents & POLLIN) != 0;
}

// A channel prefix with a dot: LCM reads subscriptions as regular expressions, the bus matches names exactly.
TEST(LcmBus, AChannelNameMatchesItselfOnly) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("lab.arm1.ARM_STATE", got.handler(), LcmBus::Delivery::Each);
  ASSERT_TRUE(publishText(bus, "labXarm1.ARM_STATE", "another arm's"));
  ASSERT_TRUE(publishText(bus, "lab.arm1.ARM_STATE", "ours"));
  bus.handleReady();
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0], bytesOf("ours"));
}

// memq:// has a notify pipe that is readable exactly while a message waits. The bus counts what it published on
// a channel it hears instead of poll()ing that pipe before each lcm_handle() (arm-sim's two calls a tick), so its
// count must match the pipe after every publication and every message taken in: one too many and lcm_handle()
// would block on an empty pipe. The count is checked before each handleReady(), so a drift fails, never hangs.
class MemqCount : public ::testing::Test {
 protected:
  void expectCountMatchesPipe(const std::string& when) {
    EXPECT_EQ(bus_.memqQueued() > 0, readable(bus_.fileno())) << when << ": " << bus_.memqQueued() << " counted";
  }
  void publish(const std::string& channel, const std::string& when) {
    ASSERT_TRUE(publishText(bus_, channel, when));
    expectCountMatchesPipe("after publishing " + when);
  }
  // Takes the messages in one by one; stops rather than call handleReady() on a count the pipe contradicts.
  int drainOneByOne() {
    int handled = 0;
    while (bus_.memqQueued() > 0 && readable(bus_.fileno()) && handled < kMaxMessages) {
      if (bus_.handleReady(1) != 1) {
        ADD_FAILURE() << "a message waits, and handleReady(1) took none in";
        break;
      }
      ++handled;
      expectCountMatchesPipe("after message " + std::to_string(handled));
    }
    EXPECT_EQ(bus_.memqQueued(), 0);
    return handled;
  }
  static constexpr int kMaxMessages = 100;
  LcmBus bus_{"memq://"};
};

TEST_F(MemqCount, ChannelsNobodyHearsAreNotCountedNorIsWhatCameBeforeTheSubscription) {
  publish("ARM_ASK", "before anyone subscribed");
  int heard = 0;
  bus_.subscribe("ARM_ASK", [&](const uint8_t*, size_t, int64_t) { ++heard; }, LcmBus::Delivery::Each);
  // A superstring, a longer name, line ends ($ alone would let "ARM_ASK\n" or "ARM_ASK\r" match "ARM_ASK").
  for (const char* unheard : {"ARM_OTHER", "xARM_ASK", "ARM_ASK2", "ARM_ASK\n", "ARM_ASK\r", "ARM_ASK\r\n"}) {
    publish(unheard, unheard);
  }
  publish("ARM_ASK", "ask");
  EXPECT_EQ(drainOneByOne(), 1);
  EXPECT_EQ(heard, 1);
}

TEST_F(MemqCount, HandlersThatPublishOrSubscribeWhileTheyRunAreCounted) {
  int asked = 0, answered = 0, late = 0;
  // Each and Newest handlers both publish from inside handleReady(), as arm-sim's nodes do.
  bus_.subscribe("ARM_ASK", [&](const uint8_t*, size_t, int64_t) {
    ++asked;
    publishText(bus_, "ARM_ANSWER", "from an Each handler");
  }, LcmBus::Delivery::Each);
  bus_.subscribe("ARM_ANSWER", [&](const uint8_t*, size_t, int64_t) {
    if (++answered == 1) {
      bus_.subscribe("ARM_LATE", [&](const uint8_t*, size_t, int64_t) { ++late; }, LcmBus::Delivery::Each);
      publishText(bus_, "ARM_LATE", "to a subscription made in a handler");
    }
  });
  for (int i = 0; i < 3; ++i) publish("ARM_ASK", "ask " + std::to_string(i));
  const int handled = drainOneByOne();
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(answered, 3);
  EXPECT_EQ(late, 1);
  EXPECT_EQ(handled, 3 + 3 + 1);
}

TEST_F(MemqCount, AStaleReadableMarkDoesNotBlock) {
  bus_.subscribe("ARM_ASK", [](const uint8_t*, size_t, int64_t) {}, LcmBus::Delivery::Each);
  publish("ARM_ASK", "ask");
  bus_.markReadable();
  EXPECT_EQ(bus_.handleReady(), 1);
  bus_.markReadable();  // as a loop watching one bus twice would, with nothing left
  // Were the mark believed, lcm_handle() would block on the empty pipe: a message from here then frees it, so
  // that the test fails instead of hanging.
  auto stale = std::async(std::launch::async, [&] { return bus_.handleReady(); });
  if (stale.wait_for(std::chrono::seconds(10)) == std::future_status::timeout) {
    ADD_FAILURE() << "handleReady() blocked on an empty pipe";
    publishText(bus_, "ARM_ASK", "to unblock it");
  }
  EXPECT_EQ(stale.get(), 0) << "nothing waits: it returns at once";
  EXPECT_FALSE(readable(bus_.fileno()));
}

TEST(LcmBus, DispatchesPublishedBytesToTheSubscriber) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_TEST", got.handler());
  const Bytes payload{0x00, 0x01, 0xFF, 0x7F, 0x80, 0x00};  // embedded zero bytes survive
  ASSERT_TRUE(bus.publish("ARM_TEST", payload.data(), payload.size()));
  EXPECT_TRUE(got.messages.empty()) << "publish must not dispatch by itself";
  EXPECT_EQ(bus.handleReady(), 1);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0], payload);
  EXPECT_GT(got.recv_utimes[0], 0);
}

TEST(LcmBus, AHandlerThatThrowsIsCaughtCountedAndTheOtherMessagesStillArrive) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_BAD", [](const uint8_t*, size_t size, int64_t) {
    if (size == 3) throw std::runtime_error("bad size");
    throw 42;  // not even a std::exception
  }, LcmBus::Delivery::Each);
  bus.subscribe("ARM_NEWEST", [](const uint8_t*, size_t, int64_t) { throw std::logic_error("newest"); });
  bus.subscribe("ARM_TEST", got.handler(), LcmBus::Delivery::Each);
  ASSERT_TRUE(publishText(bus, "ARM_BAD", "abc"));
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "one"));
  ASSERT_TRUE(publishText(bus, "ARM_BAD", "abcde"));
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "two"));
  ASSERT_TRUE(publishText(bus, "ARM_NEWEST", "x"));
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "three"));
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "four"));
  EXPECT_EQ(bus.handleReady(), 7);
  EXPECT_EQ(got.messages.size(), 4u) << "the messages after a failing handler are handled";
  EXPECT_EQ(bus.handlerFailures(), 3) << "two on ARM_BAD, one on ARM_NEWEST";
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "next"));
  EXPECT_EQ(bus.handleReady(), 1);
  EXPECT_EQ(got.messages.size(), 5u);
  EXPECT_EQ(bus.handlerFailures(), 3);
}

TEST(LcmBus, HandleReadyReturnsAtOnceWhenNothingIsWaiting) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_TEST", got.handler());
  EXPECT_EQ(bus.handleReady(), 0);
  EXPECT_TRUE(got.messages.empty());
}

TEST(LcmBus, FilenoBecomesReadableWhenAMessageWaits) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_TEST", got.handler());
  ASSERT_GE(bus.fileno(), 0);
  EXPECT_FALSE(readable(bus.fileno()));
  ASSERT_TRUE(publishText(bus, "ARM_TEST", "x"));
  EXPECT_TRUE(readable(bus.fileno()));
  EXPECT_EQ(bus.handleReady(), 1);
  EXPECT_FALSE(readable(bus.fileno()));
}

TEST(LcmBus, EachChannelGoesToItsOwnHandler) {
  LcmBus bus("memq://");
  Received a;
  Received b;
  bus.subscribe("ARM_A", a.handler());
  bus.subscribe("ARM_B", b.handler());
  ASSERT_TRUE(publishText(bus, "ARM_A", "to a"));
  ASSERT_TRUE(publishText(bus, "ARM_B", "to b"));
  ASSERT_TRUE(publishText(bus, "ARM_C", "to nobody"));
  bus.handleReady();
  ASSERT_EQ(a.messages.size(), 1u);
  ASSERT_EQ(b.messages.size(), 1u);
  EXPECT_EQ(a.messages[0], bytesOf("to a"));
  EXPECT_EQ(b.messages[0], bytesOf("to b"));
}

TEST(LcmBus, AHandlerSeesOnlyTheNewestOfTheMessagesWaiting) {
  // The loop fell behind: three states arrived before it got to handle them. The handler must see
  // only the newest one, so that a late loop acts on the latest state, never on a stale one.
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_STATE", got.handler());
  ASSERT_TRUE(publishText(bus, "ARM_STATE", "first"));
  ASSERT_TRUE(publishText(bus, "ARM_STATE", "second"));
  ASSERT_TRUE(publishText(bus, "ARM_STATE", "third"));
  EXPECT_EQ(bus.handleReady(), 3);
  ASSERT_EQ(got.messages.size(), 1u) << "dispatched " << got.messages.size() << " messages";
  EXPECT_EQ(got.messages.back(), bytesOf("third"));
  EXPECT_EQ(bus.handleReady(), 0);
  EXPECT_EQ(got.messages.size(), 1u) << "nothing is dispatched twice";
}

TEST(LcmBus, EachDeliveryHandsOverEveryWaitingMessageInOrder) {
  // A flood of garbage must not hide the one good message among it: with Delivery::Each the handler sees
  // all of them, and the node acts on the newest good one once handleReady() returns.
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_STATE", got.handler(), LcmBus::Delivery::Each);
  for (const char* text : {"garbage", "good", "garbage again"}) ASSERT_TRUE(publishText(bus, "ARM_STATE", text));
  EXPECT_EQ(bus.handleReady(), 3);
  ASSERT_EQ(got.messages.size(), 3u);
  EXPECT_EQ(got.messages[0], bytesOf("garbage"));
  EXPECT_EQ(got.messages[1], bytesOf("good"));
  EXPECT_EQ(got.messages[2], bytesOf("garbage again"));
  EXPECT_EQ(bus.handleReady(), 0);
  EXPECT_EQ(got.messages.size(), 3u) << "nothing is handed over twice";
}

TEST(LcmBus, MessagesHandledOneAtATimeAreAllDeliveredInOrder) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_LOG", got.handler());
  for (const char* text : {"1", "2", "3", "4", "5"}) {
    ASSERT_TRUE(publishText(bus, "ARM_LOG", text));
    EXPECT_EQ(bus.handleReady(), 1);
  }
  ASSERT_EQ(got.messages.size(), 5u);
  EXPECT_EQ(got.messages.front(), bytesOf("1"));
  EXPECT_EQ(got.messages.back(), bytesOf("5"));
}

TEST(LcmBus, HandleReadyTakesInAtMostMaxMessages) {
  LcmBus bus("memq://");
  Received got;
  bus.subscribe("ARM_LOG", got.handler());
  for (const char* text : {"1", "2", "3", "4", "5"}) ASSERT_TRUE(publishText(bus, "ARM_LOG", text));
  EXPECT_EQ(bus.handleReady(2), 2);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0], bytesOf("2")) << "the newest of the two taken in";
  EXPECT_TRUE(readable(bus.fileno())) << "the rest is still waiting";
  EXPECT_EQ(bus.handleReady(), 3);
  ASSERT_EQ(got.messages.size(), 2u);
  EXPECT_EQ(got.messages[1], bytesOf("5"));
}

TEST(LcmBus, AFreshMessageIsDeliveredAloneAndAnOldOneAfterWhatWaitsBehindIt) {
  ManualClock clock;
  LcmBus bus("memq://", clock);
  Received got;
  bus.subscribe("ARM_LOG", got.handler());
  constexpr int64_t kCatchUpAge_us = 60'000'000;
  bus.setCatchUpAge(kCatchUpAge_us);
  for (const char* text : {"1", "2", "3"}) ASSERT_TRUE(publishText(bus, "ARM_LOG", text));
  // memq:// stamps a message with the wall clock as it is published: the bus's clock now reads just after.
  clock.stepWall(wallUtime() - clock.wallUtime());
  // Younger than the catch-up age: the newest its sender has sent, delivered without looking for more.
  EXPECT_EQ(bus.handleReady(), 1);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0], bytesOf("1"));
  ASSERT_LT(clock.wallUtime() - got.recv_utimes[0], kCatchUpAge_us);
  EXPECT_TRUE(readable(bus.fileno())) << "the others wait for the loop's next poll";
  // Older than it: the loop fell behind, so what waits is taken in first and the newest delivered.
  clock.advance(kCatchUpAge_us * 1000);
  EXPECT_EQ(bus.handleReady(), 2);
  ASSERT_EQ(got.messages.size(), 2u);
  EXPECT_EQ(got.messages[1], bytesOf("3"));
  EXPECT_FALSE(readable(bus.fileno()));
}

// On UDP multicast (loopback, ttl=0, a port of its own): memq:// counts its messages and has no use for the mark.
TEST(LcmBus, AReadableMarkSkipsTheCheckAndIsUsedOnce) {
  LcmBus bus("udpm://239.255.76.67:7922?ttl=0");
  Received got;
  bus.subscribe("ARM_LOG", got.handler());
  EXPECT_EQ(bus.handleReady(), 0) << "nothing waits: it returns at once";
  ASSERT_TRUE(publishText(bus, "ARM_LOG", "1"));
  pollfd arrived{bus.fileno(), POLLIN, 0};
  ASSERT_EQ(poll(&arrived, 1, 10'000), 1) << "the message did not come back by multicast loopback";
  bus.markReadable();  // as the event loop does once its poll() saw the fd readable
  EXPECT_EQ(bus.handleReady(), 1);
  EXPECT_EQ(bus.handleReady(), 0) << "the mark is spent: an empty bus is asked, never read blocking";
}

TEST(LcmBus, PublisherRoundTripsAJointState) {
  LcmBus bus("memq://");
  arm::joint_state_t received;
  int decoded = 0;
  int undecodable = 0;
  bus.subscribe("ARM_STATE", [&](const uint8_t* data, size_t size, int64_t) {
    if (decodeChecked(received, data, size)) {
      ++decoded;
    } else {
      ++undecodable;
    }
  });
  Publisher<arm::joint_state_t> publisher(bus, "ARM_STATE");
  EXPECT_EQ(publisher.channel(), "ARM_STATE");

  arm::joint_state_t sent;
  sent.utime = 123'456'789;
  sent.seq = 17;
  sent.command_seq = -1;
  sent.num_joints = 3;
  sent.position = {0.1, -0.2, 0.3};
  sent.velocity = {1.5, 0.0, -2.5};
  sent.torque = {2.943, 1.962, 0.0981};
  ASSERT_TRUE(publisher.publish(sent));
  EXPECT_EQ(bus.handleReady(), 1);
  ASSERT_EQ(decoded, 1);
  EXPECT_EQ(undecodable, 0);
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.seq, sent.seq);
  EXPECT_EQ(received.command_seq, sent.command_seq);
  EXPECT_EQ(received.num_joints, 3);
  EXPECT_EQ(received.position, sent.position);
  EXPECT_EQ(received.velocity, sent.velocity);
  EXPECT_EQ(received.torque, sent.torque);

  // The buffer is reused: a bigger message after a smaller one still goes out whole.
  arm::joint_state_t small;
  small.num_joints = 0;
  ASSERT_TRUE(publisher.publish(small));
  EXPECT_EQ(bus.handleReady(), 1);
  sent.seq = 18;
  sent.position = {0.4, 0.5, 0.6};
  ASSERT_TRUE(publisher.publish(sent));
  EXPECT_EQ(bus.handleReady(), 1);
  EXPECT_EQ(decoded, 3);
  EXPECT_EQ(received.seq, 18);
  EXPECT_EQ(received.position, sent.position);
}

TEST(LcmBus, InvalidUrlThrowsAHelpfulError) {
  try {
    LcmBus bus("bogus://x");
    FAIL() << "no exception for an invalid URL";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bogus://x"), std::string::npos) << message;
    EXPECT_NE(message.find("URL"), std::string::npos) << message;
  }
}

// ---------------------------------------------------------------------------------------------
// RateLimiter

constexpr int64_t kSecond = 1'000'000'000;

TEST(RateLimiter, LetsTheFirstMessageThrough) {
  RateLimiter limiter(kSecond);
  int64_t suppressed = -1;
  EXPECT_TRUE(limiter.allow(5 * kSecond, suppressed));
  EXPECT_EQ(suppressed, 0);
}

TEST(RateLimiter, FirstMessageAtTimeZeroOrNegativeTimes) {
  // The monotonic clock may start anywhere; "never logged" must not be confused with t = 0.
  RateLimiter at_zero(kSecond);
  int64_t suppressed = -1;
  EXPECT_TRUE(at_zero.allow(0, suppressed));
  EXPECT_FALSE(at_zero.allow(kSecond - 1, suppressed));
  RateLimiter negative(kSecond);
  EXPECT_TRUE(negative.allow(-3 * kSecond, suppressed));
  EXPECT_FALSE(negative.allow(-3 * kSecond + 1, suppressed));
  EXPECT_TRUE(negative.allow(-2 * kSecond, suppressed));
  EXPECT_EQ(suppressed, 1);
}

TEST(RateLimiter, HoldsBackWithinTheIntervalAndReportsHowMany) {
  RateLimiter limiter(kSecond);
  int64_t suppressed = -1;
  const int64_t t0 = 100 * kSecond;
  ASSERT_TRUE(limiter.allow(t0, suppressed));
  for (int i = 1; i <= 4; ++i) {
    suppressed = -7;
    EXPECT_FALSE(limiter.allow(t0 + i * kSecond / 5 - 1, suppressed)) << i;
    EXPECT_EQ(suppressed, -7) << "a held-back call leaves the output alone";
  }
  EXPECT_FALSE(limiter.allow(t0 + kSecond - 1, suppressed));
  EXPECT_TRUE(limiter.allow(t0 + kSecond, suppressed));  // exactly one interval later
  EXPECT_EQ(suppressed, 5);
  // The count starts again, and the interval runs from the last message let through.
  EXPECT_FALSE(limiter.allow(t0 + kSecond + kSecond / 2, suppressed));
  EXPECT_FALSE(limiter.allow(t0 + 2 * kSecond - 1, suppressed));
  EXPECT_TRUE(limiter.allow(t0 + 2 * kSecond, suppressed));
  EXPECT_EQ(suppressed, 2);
  EXPECT_TRUE(limiter.allow(t0 + 10 * kSecond, suppressed));
  EXPECT_EQ(suppressed, 0);
}

TEST(RateLimiter, ZeroIntervalLetsEverythingThrough) {
  RateLimiter limiter(0);
  int64_t suppressed = -1;
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(limiter.allow(42, suppressed));
    EXPECT_EQ(suppressed, 0);
  }
}

}  // namespace
}  // namespace arm
