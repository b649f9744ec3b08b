// The queue's order as `talus run` takes it: the dearest run first, or the campaign's order with
// order: listed (the order itself: tests/study/queue/test_queue.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scratch.hpp"
#include "talus_exec.hpp"

// talus run queues by cost: a campaign listed small first runs its larger run first, unless order: listed.
TEST(Queue, TalusRunStartsTheDearestRunFirstUnlessListed) {
  static const talus_test::Scratch scratch("queue_order");
  const std::string body =
      "defaults: {dt_factor: 0.03, settle_rest_velocity: 0.01, rest_velocity: 0.05, quiet_tff: 1, max_tff: 30}\n"
      "runs:\n"
      "  - {particles: 60}\n"
      "  - {particles: 150}\n";
  for (const bool listed : {false, true}) {
    const auto dir = scratch.fresh_dir(listed ? "listed" : "longest");
    std::ofstream(dir / "c.yaml") << "name: order-test\n" << (listed ? "order: listed\n" : "") << body;
    const auto e = talus_test::run_talus(
        {"run", "c.yaml", "--store", "s.h5", "--jobs", "1", "--threads", "1", "--checkpoint-minutes", "0"}, dir.string());
    ASSERT_EQ(e.rc, 0) << e.out << e.err;
    const std::string log = talus_test::slurp((dir / "s.log").string());
    const auto small = log.find("(particles=60)"), large = log.find("(particles=150)");
    ASSERT_NE(small, std::string::npos) << log;
    ASSERT_NE(large, std::string::npos) << log;
    if (listed) EXPECT_LT(small, large) << "the campaign's order: " << log;
    else EXPECT_LT(large, small) << "the dearer run first: " << log;
  }
}
