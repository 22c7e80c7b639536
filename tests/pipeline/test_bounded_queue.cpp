#include "kazeslam/pipeline/bounded_queue.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace kazeslam::pipeline {
namespace {

TEST(BoundedQueue, DeliversEveryItemInOrderThroughASmallCapacity) {
  BoundedQueue<int> queue(2);
  std::thread producer([&] {
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(queue.push(i));
    queue.close();
  });
  std::vector<int> received;
  while (std::optional<int> item = queue.pop()) received.push_back(*item);
  producer.join();
  ASSERT_EQ(received.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(received[static_cast<std::size_t>(i)], i);
}

TEST(BoundedQueue, CloseReleasesAProducerBlockedOnAFullQueue) {
  BoundedQueue<int> queue(1);
  ASSERT_TRUE(queue.push(1));
  bool second_push = true;
  std::thread producer([&] { second_push = queue.push(2); });  // blocks: the queue is full
  queue.close();
  producer.join();
  EXPECT_FALSE(second_push);
  EXPECT_EQ(queue.pop(), 1);  // what was queued before close() is still drained
  EXPECT_EQ(queue.pop(), std::nullopt);
}

TEST(BoundedQueue, CloseReleasesAWaitingConsumer) {
  BoundedQueue<int> queue(3);
  std::optional<int> popped = 0;
  std::thread consumer([&] { popped = queue.pop(); });
  queue.close();
  consumer.join();
  EXPECT_EQ(popped, std::nullopt);
  EXPECT_FALSE(queue.push(4));
}

TEST(BoundedQueue, RefusesZeroCapacity) { EXPECT_THROW(BoundedQueue<int>(0), std::invalid_argument); }

}  // namespace
}  // namespace kazeslam::pipeline
