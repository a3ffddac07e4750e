// engine/huge_page_allocator.hpp: large blocks come from huge-page-advised
// memory, each at its own colour (offset into its first 2 MiB page) so that
// arrays read at one index do not meet in one cache set; every block holds
// what is written to it and is freed through the path it came from (ASan
// checks the pairing in the asan preset).
#include "engine/huge_page_allocator.hpp"
#include "engine/uninitialised_vector.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using engine::HugePageAllocator;

std::uintptr_t address(const void* p) {
    return reinterpret_cast<std::uintptr_t>(p);
}

// The VmFlags line of the mapping holding p in /proc/self/smaps ("hg":
// advised MADV_HUGEPAGE); empty where there is no such file (not Linux).
std::string vm_flags_of(const void* p) {
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t lo = 0, hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
            inside = lo <= address(p) && address(p) < hi;
            continue;
        }
        if (inside && line.rfind("VmFlags:", 0) == 0) return line;
    }
    return "";
}

TEST(HugePageAllocator, LargeBlocksEachStartAtTheirOwnOffsetIntoA2MiBPage) {
    const std::size_t n = engine::kHugePageThreshold / sizeof(std::uint32_t) + 1000;
    std::vector<std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>>> blocks;
    std::set<std::uintptr_t> offsets;
    for (int k = 0; k < 8; ++k) {
        blocks.emplace_back(n);
        const std::uintptr_t offset = address(blocks.back().data()) % engine::kHugePage;
        EXPECT_EQ(offset % engine::kColourStep, 0u) << "block " << k << " starts off its colour";
        EXPECT_LT(offset, engine::kColours * engine::kColourStep);
        offsets.insert(offset);
    }
    EXPECT_EQ(offsets.size(), blocks.size()); // one colour each
    for (auto& b : blocks) {                  // every element is writable and keeps its value
        std::iota(b.begin(), b.end(), 0u);
        EXPECT_EQ(b.front(), 0u);
        EXPECT_EQ(b.back(), n - 1);
    }
}

TEST(HugePageAllocator, LargeBlocksAreAdvisedAsHugePages) {
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> big(engine::kHugePageThreshold /
                                                                     sizeof(std::uint32_t));
    const std::string flags = vm_flags_of(big.data());
    if (flags.empty()) GTEST_SKIP() << "no /proc/self/smaps to read the advice from";
    EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> small(1000);
    EXPECT_EQ(vm_flags_of(small.data()).find(" hg"), std::string::npos); // ordinary memory
}

TEST(HugePageAllocator, SmallBlocksAreOrdinaryAndAllSizesRoundTrip) {
    for (std::size_t bytes : {std::size_t(8), std::size_t(1) << 20, engine::kHugePageThreshold - 8,
                              engine::kHugePageThreshold, 3 * engine::kHugePageThreshold + 12}) {
        std::vector<double, HugePageAllocator<double>> v(bytes / sizeof(double), 1.5);
        v.push_back(2.5); // reallocates: the old block is freed through its own path
        EXPECT_EQ(v.front(), 1.5);
        EXPECT_EQ(v.back(), 2.5);
    }
}

TEST(HugePageAllocator, ListsGrowingForOverwriteKeepTheirValuesWhereWritten) {
    engine::UninitialisedVector<std::uint32_t> v;
    const std::size_t n = 3 * engine::kHugePageThreshold / sizeof(std::uint32_t);
    engine::resize_for_overwrite(v, n);
    std::iota(v.begin(), v.end(), 7u);
    EXPECT_EQ(v[n / 2], n / 2 + 7);
    engine::resize_for_overwrite(v, 2 * n); // fresh memory
    std::iota(v.begin(), v.end(), 1u);
    EXPECT_EQ(v[2 * n - 1], 2 * n);
}

} // namespace
