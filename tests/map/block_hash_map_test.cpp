#include "airhunt/map/block_hash_map.hpp"
#include "airhunt/map/packed_key_map.hpp"
#include "airhunt/map/voxel_labels.hpp"

#include <gtest/gtest.h>

#include <map>
#include <unordered_map>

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

// PackedKeyMap against std::unordered_map under random sets, overwrites and erasures on a small
// key range (long probe runs, many backward shifts, several rehashes).
TEST(PackedKeyMap, AgreesWithAStdMapUnderRandomSetsAndErasures) {
  Rng rng(5);
  PackedKeyMap dut;
  std::unordered_map<std::uint64_t, std::uint64_t> reference;
  const auto random_key = [&] {
    return PackIndex(VoxelKey{static_cast<std::int32_t>(rng.UniformInt(-12, 12)),
                              static_cast<std::int32_t>(rng.UniformInt(-12, 12)),
                              static_cast<std::int32_t>(rng.UniformInt(-2, 2))});
  };
  for (int step = 0; step < 20000; ++step) {
    const std::uint64_t k = random_key();
    if (rng.Uniform01() < 0.4) {
      EXPECT_EQ(dut.Erase(k), reference.erase(k) == 1) << "step " << step;
    } else {
      const std::uint64_t v = rng.Next();
      EXPECT_EQ(dut.Set(k, v), reference.count(k) == 0) << "step " << step;
      reference[k] = v;
    }
    ASSERT_EQ(dut.size(), reference.size()) << "step " << step;
    if (step % 500 == 0) {
      // Every key of the range: present ones with their value, absent ones absent.
      for (int z = -2; z <= 2; ++z) {
        for (int y = -12; y <= 12; ++y) {
          for (int x = -12; x <= 12; ++x) {
            const std::uint64_t q = PackIndex(VoxelKey{x, y, z});
            const auto it = reference.find(q);
            ASSERT_EQ(dut.Contains(q), it != reference.end()) << "step " << step;
            if (it != reference.end()) {
              ASSERT_EQ(dut.Get(q), it->second) << "step " << step;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(dut.Get(PackIndex(VoxelKey{100, 100, 100}), 7), 7u);  // absent: the default given
  dut.Clear();
  EXPECT_TRUE(dut.empty());
  EXPECT_FALSE(dut.Contains(random_key()));
}

// VoxelLabels through one cursor (reads and writes) against std::map, on keys that straddle
// block boundaries and negative coordinates; a second cursor and the cursor-less Get agree.
TEST(VoxelLabels, CursorReadsAndWritesAgreeWithAStdMap) {
  Rng rng(11);
  VoxelLabels<std::uint32_t> dut;
  VoxelLabels<std::uint32_t>::Cursor cursor(&dut);
  std::map<VoxelKey, std::uint32_t> reference;
  const auto random_key = [&] {
    return VoxelKey{static_cast<std::int32_t>(rng.UniformInt(-20, 20)),
                    static_cast<std::int32_t>(rng.UniformInt(-20, 20)),
                    static_cast<std::int32_t>(rng.UniformInt(-9, 9))};
  };
  for (int step = 0; step < 20000; ++step) {
    const VoxelKey k = random_key();
    const auto it = reference.find(k);
    const std::uint32_t expected = it == reference.end() ? 0u : it->second;
    ASSERT_EQ(cursor.Get(k), expected) << "step " << step;
    if (rng.Uniform01() < 0.5) {
      const std::uint32_t v = rng.Uniform01() < 0.2 ? 0u : static_cast<std::uint32_t>(rng.UniformInt(1, 1000));
      cursor.Set(k, v);
      reference[k] = v;
      ASSERT_EQ(cursor.Get(k), v) << "step " << step;  // a block created by Set is seen at once
    }
  }
  VoxelLabels<std::uint32_t>::Cursor other(&dut);
  for (int z = -9; z <= 9; ++z) {
    for (int y = -20; y <= 20; ++y) {
      for (int x = -20; x <= 20; ++x) {
        const VoxelKey k{x, y, z};
        const auto it = reference.find(k);
        const std::uint32_t expected = it == reference.end() ? 0u : it->second;
        ASSERT_EQ(dut.Get(k), expected);
        ASSERT_EQ(other.Get(k), expected);
      }
    }
  }
  // One block per 8^3 region that holds a label now (reads create none; a block whose labels
  // all returned to 0 was freed, issue 23).
  std::map<BlockKey, int> blocks_set;
  for (const auto& [k, v] : reference) {
    if (v != 0) ++blocks_set[BlockOf(k)];
  }
  EXPECT_EQ(dut.NumBlocks(), blocks_set.size());
  dut.Clear();
  EXPECT_EQ(dut.NumBlocks(), 0u);
  EXPECT_EQ(dut.Get(VoxelKey{1, 2, 3}), 0u);
}

// Regression (issue 23): the frontier clusterer's ownership labels never freed a block, so their
// memory grew over a long episode as clusters came and went.
TEST(VoxelLabels, BlocksAreFreedWhenTheirLabelsReturnToZero) {
  VoxelLabels<std::uint32_t> dut;
  VoxelLabels<std::uint32_t>::Cursor cursor(&dut);
  for (int round = 0; round < 50; ++round) {
    // A "cluster" of 400 voxels in a new place each round, removed before the next one.
    for (int i = 0; i < 400; ++i) cursor.Set(VoxelKey{round * 40 + i % 20, i / 20, 0}, 7u);
    EXPECT_GT(dut.NumBlocks(), 0u);
    for (int i = 0; i < 400; ++i) cursor.Set(VoxelKey{round * 40 + i % 20, i / 20, 0}, 0u);
    ASSERT_EQ(dut.NumBlocks(), 0u) << "round " << round;
  }
  cursor.Set(VoxelKey{1, 1, 1}, 0u);  // clearing an absent label creates no block
  EXPECT_EQ(dut.NumBlocks(), 0u);
  // Freeing one block keeps the others' labels (the last block takes the freed index).
  cursor.Set(VoxelKey{0, 0, 0}, 1u);
  cursor.Set(VoxelKey{8, 0, 0}, 2u);
  cursor.Set(VoxelKey{16, 0, 0}, 3u);
  cursor.Set(VoxelKey{0, 0, 0}, 0u);
  EXPECT_EQ(dut.NumBlocks(), 2u);
  EXPECT_EQ(cursor.Get(VoxelKey{8, 0, 0}), 2u);
  EXPECT_EQ(cursor.Get(VoxelKey{16, 0, 0}), 3u);
  EXPECT_EQ(dut.Get(VoxelKey{0, 0, 0}), 0u);
}

// A cursor that cached a missing block sees a later Set of that block through the same cursor.
TEST(VoxelLabels, AMissCachedByTheCursorDoesNotHideALaterSet) {
  VoxelLabels<std::uint8_t> dut;
  VoxelLabels<std::uint8_t>::Cursor cursor(&dut);
  EXPECT_EQ(cursor.Get(VoxelKey{3, 3, 3}), 0);
  cursor.Set(VoxelKey{4, 4, 4}, 7);  // same block as (3, 3, 3)
  EXPECT_EQ(cursor.Get(VoxelKey{4, 4, 4}), 7);
  EXPECT_EQ(cursor.Get(VoxelKey{3, 3, 3}), 0);
  EXPECT_EQ(dut.Get(VoxelKey{4, 4, 4}), 7);
}

}  // namespace
}  // namespace airhunt::map
