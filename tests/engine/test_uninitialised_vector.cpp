// engine/uninitialised_vector.hpp: growth for overwrite takes fresh memory with
// headroom (so that lists growing a little from rebuild to rebuild keep their
// pages), shrinking and regrowing within the capacity keeps the memory, and the
// vector is otherwise an ordinary std::vector.
#include "engine/uninitialised_vector.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using engine::UninitialisedVector;

TEST(UninitialisedVector, GrowthForOverwriteLeavesAnEighthOfHeadroom) {
    UninitialisedVector<std::uint32_t> v;
    engine::resize_for_overwrite(v, 8000);
    EXPECT_EQ(v.size(), 8000u);
    EXPECT_GE(v.capacity(), 9000u);
    EXPECT_LT(v.capacity(), 16000u); // not std::vector's doubling
}

TEST(UninitialisedVector, ResizesWithinTheCapacityKeepTheMemory) {
    UninitialisedVector<std::uint32_t> v;
    engine::resize_for_overwrite(v, 8000);
    const std::uint32_t* first = v.data();
    engine::resize_for_overwrite(v, 3000);
    engine::resize_for_overwrite(v, 8900); // grown by less than the headroom
    EXPECT_EQ(v.size(), 8900u);
    EXPECT_EQ(v.data(), first);
    engine::resize_for_overwrite(v, 20000); // beyond: fresh memory
    EXPECT_EQ(v.size(), 20000u);
    EXPECT_GE(v.capacity(), 22500u);
}

TEST(UninitialisedVector, IsAnOrdinaryVectorOtherwise) {
    UninitialisedVector<std::uint32_t> v(5, 7u); // an explicit value is still written
    for (auto x : v)
        EXPECT_EQ(x, 7u);
    v.push_back(9);
    v.insert(v.end(), {1u, 2u});
    ASSERT_EQ(v.size(), 8u);
    EXPECT_EQ(v[5], 9u);
    EXPECT_EQ(v[7], 2u);
    const UninitialisedVector<std::uint32_t> w(v);
    EXPECT_EQ(w, v);
}

} // namespace
