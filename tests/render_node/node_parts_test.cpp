// The render node's parts that need neither GL nor a master: test hooks from the environment.
// (The channel, the mirror, the pass and the swap sync run in the wall tests, real processes.)
#include "core/error.h"
#include "test_hooks.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace npr {
namespace {

TEST(NodeTestHooks, ParseDropDeltaAndExitAfter) {
    const NodeTestHooks h = parseNodeTestHooks("drop-delta=30,exit-after=100");
    ASSERT_TRUE(h.dropDelta.has_value());
    EXPECT_EQ(*h.dropDelta, 30u);
    EXPECT_EQ(h.exitAfter, 100u);
    const NodeTestHooks none = parseNodeTestHooks("");
    EXPECT_FALSE(none.dropDelta.has_value());
    EXPECT_EQ(none.exitAfter, 0u);
}

TEST(NodeTestHooks, AnUnknownHookOrABadNumberIsNamed) {
    try {
        parseNodeTestHooks("drop-delta=30,explode=1");
        FAIL() << "an unknown hook was taken";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("NPR_NODE_TEST_HOOKS: explode is not a hook"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(parseNodeTestHooks("drop-delta=3x"), InputError);
    EXPECT_THROW(parseNodeTestHooks("drop-delta"), InputError);
}

TEST(NodeTestHooks, ComeFromTheEnvironmentOnly) {
    ::unsetenv("NPR_NODE_TEST_HOOKS");
    EXPECT_FALSE(nodeTestHooksFromEnvironment().dropDelta.has_value());
    ::setenv("NPR_NODE_TEST_HOOKS", "drop-delta=7", 1);
    EXPECT_EQ(nodeTestHooksFromEnvironment().dropDelta.value_or(0), 7u);
    ::unsetenv("NPR_NODE_TEST_HOOKS");
}

} // namespace
} // namespace npr
