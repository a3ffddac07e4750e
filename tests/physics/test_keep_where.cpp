// physics::keep_where against std::copy_if: every length from 0 to 70 (whole
// vectors, a partial last one, none), random and all-or-nothing flags, into a
// separate row and in place, for indices and doubles. The row past the kept
// entries is poisoned first, so a kernel that drops, repeats, reorders or
// keeps an entry it should not fails; so does one that writes beyond
// kKeepSlack past the kept entries (the guard after the slack must survive).
#include "physics/keep_where.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace {

template <class T>
std::vector<T> expected(const std::vector<std::uint32_t>& flag, const std::vector<T>& from) {
    std::vector<T> out;
    for (std::size_t k = 0; k < from.size(); ++k)
        if (flag[k]) out.push_back(from[k]);
    return out;
}

template <class T>
void check_all_lengths(T (*value)(std::mt19937&)) {
    std::mt19937 rng(7);
    const T poison = value(rng), guard = value(rng);
    for (std::size_t n = 0; n <= 70; ++n)
        for (int pattern = 0; pattern < 4; ++pattern) {
            std::vector<std::uint32_t> flag(n);
            for (auto& f : flag)
                f = pattern == 0 ? 0u : pattern == 1 ? 1u : static_cast<std::uint32_t>(rng() % 2);
            std::vector<T> from(n);
            for (auto& v : from)
                v = value(rng);
            const auto want = expected(flag, from);
            for (const bool in_place : {false, true}) {
                // n entries, the slack, then one guard entry that must not be written.
                std::vector<T> row(n + physics::kKeepSlack + 1, poison);
                row.back() = guard;
                if (in_place) std::copy(from.begin(), from.end(), row.begin());
                const T* src = in_place ? row.data() : from.data();
                const std::size_t kept = physics::keep_where(flag.data(), n, src, row.data());
                ASSERT_EQ(kept, want.size()) << "n = " << n << ", pattern " << pattern;
                EXPECT_TRUE(std::equal(want.begin(), want.end(), row.begin()))
                    << "n = " << n << ", pattern " << pattern << ", in place " << in_place;
                EXPECT_EQ(row.back(), guard) << "wrote past the slack, n = " << n;
                std::vector<T> portable(n + physics::kKeepSlack, poison);
                ASSERT_EQ(
                    physics::keep_where_portable(flag.data(), n, from.data(), portable.data()),
                    want.size());
                EXPECT_TRUE(std::equal(want.begin(), want.end(), portable.begin()));
            }
        }
}

} // namespace

TEST(KeepWhere, IndicesEqualCopyIfForEveryLength) {
    check_all_lengths<std::uint32_t>(
        [](std::mt19937& r) { return static_cast<std::uint32_t>(r()); });
}

TEST(KeepWhere, DoublesEqualCopyIfForEveryLength) {
    check_all_lengths<double>(
        [](std::mt19937& r) { return std::uniform_real_distribution<double>(-1e3, 1e3)(r); });
}

TEST(KeepWhere, PositionsAreTheFlaggedIndicesPlusTheOffset) {
    std::mt19937 rng(11);
    for (std::size_t n = 0; n <= 40; ++n) {
        std::vector<std::uint32_t> flag(n), want;
        for (std::size_t k = 0; k < n; ++k) {
            flag[k] = static_cast<std::uint32_t>(rng() % 2);
            if (flag[k]) want.push_back(static_cast<std::uint32_t>(100 + k));
        }
        std::vector<std::uint32_t> out(n);
        ASSERT_EQ(physics::positions_where(flag.data(), n, 100, out.data()), want.size());
        EXPECT_TRUE(std::equal(want.begin(), want.end(), out.begin())) << "n = " << n;
    }
}
