// An allocator for the engine's largest arrays, the neighbour and interaction
// lists (engine/uninitialised_vector.hpp): blocks of 4 MiB or more are placed
// in memory advised as transparent huge pages. The compaction into
// interaction lists streams through both, tens to hundreds of MB, and with
// 4 KiB pages it ran 6 % (1 thread) to 18 % (2 threads) slower (Mach 10
// turbulence, 40^3; docs/results/speed.md). Each block starts at its own
// offset into its first page (a "colour"): arrays read at the same index, all
// starting at one offset in a 2 MiB page, would meet in one cache set.
// Smaller blocks, and systems without madvise, get ordinary memory. (Particle
// columns stay ordinary vectors: at 64^3 each is 2 MiB, and a colour offset
// would double its pages.)
//
//   std::vector<std::uint32_t, engine::HugePageAllocator<std::uint32_t>> index(n);
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace engine {

inline constexpr std::size_t kHugePage = std::size_t(2) << 20;
inline constexpr std::size_t kHugePageThreshold = std::size_t(4) << 20;
// Colours step by a cache line and a 4 KiB page, so that both the L1's and
// the L2's set index differ between blocks.
inline constexpr std::size_t kColourStep = 4096 + 64;
inline constexpr std::size_t kColours = 31;

inline void* allocate_huge_aware(std::size_t bytes) {
    if (bytes < kHugePageThreshold) return ::operator new(bytes);
    static std::atomic<std::size_t> next_colour{0};
    const std::size_t colour = next_colour.fetch_add(1, std::memory_order_relaxed) % kColours;
    const std::size_t offset = colour * kColourStep; // < kHugePage: the base is p rounded down
    const std::size_t rounded = (bytes + offset + kHugePage - 1) / kHugePage * kHugePage;
    void* base = std::aligned_alloc(kHugePage, rounded);
    if (!base) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(base, rounded, MADV_HUGEPAGE); // advice only: ordinary pages if refused
#endif
    return static_cast<std::byte*>(base) + offset;
}

inline void deallocate_huge_aware(void* p, std::size_t bytes) noexcept {
    if (bytes < kHugePageThreshold) {
        ::operator delete(p);
        return;
    }
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    std::free(reinterpret_cast<void*>(at - at % kHugePage));
}

template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocate_huge_aware(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { deallocate_huge_aware(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept {
        return true;
    }
};

} // namespace engine
