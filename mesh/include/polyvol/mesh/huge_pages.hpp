// SPDX-License-Identifier: MIT
#pragma once
/// Transparent huge pages for large buffers: on this kind of VM a page fault per 4 KiB of a
/// fresh array costs about a third of building a 10-million-tetrahedron topology, and about
/// 40 % of converting a VTK legacy file.
#include <cstddef>
#include <cstdint>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace polyvol {

/// Asks for huge pages on [data, data + bytes) before its first touch (no-op off Linux or
/// below 4 MiB).
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#ifdef __linux__
    constexpr std::uintptr_t huge = 2u << 20;
    if (bytes < 2 * huge) return;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)data, (void)bytes;
#endif
}

/// v.reserve(n), the new buffer in huge pages.
template <class T, class Allocator>
void reserve_huge(std::vector<T, Allocator>& v, std::size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
}

}  // namespace polyvol
