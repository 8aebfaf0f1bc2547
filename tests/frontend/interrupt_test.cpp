// The SIGINT handler: the first signal sets the cancel flag, the second exits with 130, and the
// previous disposition comes back afterwards.
#include "host/interrupt.h"

#include <gtest/gtest.h>

#include <csignal>

namespace pg {
namespace {

TEST(Interrupt, FirstSignalSetsTheCancelFlag) {
    ScopedInterruptHandler handler;
    ASSERT_NE(handler.cancelFlag(), nullptr);
    EXPECT_FALSE(handler.cancelFlag()->load());
    EXPECT_FALSE(handler.interrupted());
    std::raise(SIGINT);
    EXPECT_TRUE(handler.cancelFlag()->load());
    EXPECT_TRUE(handler.interrupted());
}

TEST(Interrupt, FlagIsClearedForTheNextHandler) {
    {
        ScopedInterruptHandler first;
        std::raise(SIGINT);
        EXPECT_TRUE(first.interrupted());
    }
    ScopedInterruptHandler second;
    EXPECT_FALSE(second.interrupted());
}

TEST(Interrupt, OnlyOneHandlerAtATime) {
    ScopedInterruptHandler handler;
    EXPECT_THROW(ScopedInterruptHandler(), std::logic_error);
}

TEST(Interrupt, RestoresThePreviousDisposition) {
    struct sigaction ignore {
    }, previous{}, after{};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ASSERT_EQ(sigaction(SIGINT, &ignore, &previous), 0);
    { ScopedInterruptHandler handler; }
    ASSERT_EQ(sigaction(SIGINT, &previous, &after), 0);
    EXPECT_EQ(after.sa_handler, SIG_IGN);
}

TEST(InterruptDeathTest, SecondSignalExitsAtOnceWith130) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(
        {
            ScopedInterruptHandler handler;
            std::raise(SIGINT);
            std::raise(SIGINT);
            std::exit(0);  // not reached
        },
        ::testing::ExitedWithCode(130), "interrupted again");
}

}  // namespace
}  // namespace pg
