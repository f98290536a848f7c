#include "airhunt/map/block_hash_map.hpp"

#include <gtest/gtest.h>

#include <map>

#include "airhunt/core/rng.hpp"

namespace airhunt::map {
namespace {

struct Payload {
  int value = 0;
};

TEST(BlockHashMap, FindOrCreateThenFindAgreesWithStdMap) {
  BlockHashMap<Payload> dut;
  std::map<std::uint64_t, int> reference;
  Rng rng(11);
  for (int i = 0; i < 5000; ++i) {
    const BlockKey k{static_cast<std::int32_t>(rng.UniformInt(-40, 40)),
                     static_cast<std::int32_t>(rng.UniformInt(-40, 40)),
                     static_cast<std::int32_t>(rng.UniformInt(-3, 3))};
    bool created = false;
    Payload* p = dut.FindOrCreate(k, &created);
    EXPECT_EQ(created, reference.count(PackIndex(k)) == 0);
    p->value += 1;
    reference[PackIndex(k)] += 1;
  }
  EXPECT_EQ(dut.size(), reference.size());
  for (const auto& [packed, count] : reference) {
    const Payload* p = dut.Find(UnpackIndex(packed));
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->value, count);
  }
  EXPECT_EQ(dut.Find(BlockKey{1000, 0, 0}), nullptr);
  for (std::size_t i = 0; i < dut.size(); ++i) EXPECT_EQ(dut.Find(dut.KeyAt(i)), &dut.BlockAt(i));
}

TEST(BlockHashMap, PointersStayValidAcrossRehash) {
  BlockHashMap<Payload> dut;
  Payload* first = dut.FindOrCreate(BlockKey{0, 0, 0});
  first->value = 42;
  for (int i = 1; i < 3000; ++i) dut.FindOrCreate(BlockKey{i, -i, 0});
  EXPECT_EQ(dut.Find(BlockKey{0, 0, 0}), first);
  EXPECT_EQ(first->value, 42);
}

}  // namespace
}  // namespace airhunt::map
