// A vector of scalars whose resize() leaves new elements unwritten, for the
// large arrays a parallel loop fills whole (neighbour and interaction lists).
// std::vector's resize() zero-fills on the calling thread; on these arrays,
// hundreds of MB, that serial memset and its page faults cost more than the
// parallel fill, and place every page on the first thread's memory node.
// Blocks of 4 MiB or more come from huge-page-advised memory
// (engine/huge_page_allocator.hpp).
//
//   engine::UninitialisedVector<std::uint32_t> index;
//   engine::resize_for_overwrite(index, total); // then fill in parallel
#pragma once

#include "engine/huge_page_allocator.hpp"

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

namespace engine {

template <class T>
struct DefaultInitAllocator : HugePageAllocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    // No arguments: default-initialise (for scalars, leave the bytes as they
    // are). With arguments, std::allocator_traits constructs as usual.
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
};

template <class T>
using UninitialisedVector = std::vector<T, DefaultInitAllocator<T>>;

// Sizes v to n elements that the caller will overwrite, all of them. Growth
// takes fresh memory without copying the old elements (std::vector would copy
// them, serially) and leaves 1/8 headroom, so that lists that grow a little
// from one rebuild to the next keep their pages.
template <class T>
void resize_for_overwrite(UninitialisedVector<T>& v, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n > v.capacity()) {
        UninitialisedVector<T>().swap(v);
        v.reserve(n + n / 8);
    }
    v.resize(n);
}

} // namespace engine
