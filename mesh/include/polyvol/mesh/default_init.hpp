// SPDX-License-Identifier: MIT
#pragma once
/// Buffers that are sized and then written whole (decoded file data, inflated zlib blocks,
/// a writer's output chunks): std::vector::resize would first zero every byte, one more
/// pass over fresh memory (19 % of a VTK legacy conversion). DefaultInitVector<T> is a
/// std::vector whose resize() and size constructor default-initialise instead, leaving
/// trivial values (numbers, glm vectors) unwritten; everything else is std::vector's.
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace polyvol {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

    /// Value-initialisation (what resize(n) asks for) becomes default-initialisation.
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T>
using DefaultInitVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace polyvol
