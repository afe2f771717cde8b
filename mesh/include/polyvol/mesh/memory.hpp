// SPDX-License-Identifier: MIT
#pragma once
/// The memory guard: one process-wide budget that the code about to make a big allocation
/// whose size it can predict (a mesh from its header's counts, a topology from its cells, an
/// image from its size) checks first, so an input that would not fit is a clear
/// polyvol::Error ("... would need 4.6 MB, more than the memory limit of 1 MB") and not the
/// system killing the process halfway. The default is 80% of the machine's physical memory;
/// the polyvol command sets it from --max-memory. Estimates are of the data structures
/// themselves, not a bound on every temporary.
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

/// Physical memory in bytes (sysconf), 0 when unknown.
inline std::uint64_t physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return 0;
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

/// The most memory this process has held resident so far (getrusage), 0 when unknown.
inline std::uint64_t peak_resident_bytes() {
    struct rusage u {};
    if (::getrusage(RUSAGE_SELF, &u) != 0 || u.ru_maxrss < 0) return 0;
    return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

/// The memory this process holds resident now (/proc/self/statm), 0 when unknown.
inline std::uint64_t resident_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long long size = 0, resident = 0;
    const int got = std::fscanf(f, "%llu %llu", &size, &resident);
    std::fclose(f);
    const long page = ::sysconf(_SC_PAGE_SIZE);
    return got == 2 && page > 0 ? static_cast<std::uint64_t>(resident) * static_cast<std::uint64_t>(page) : 0;
}

/// What the process held when the guard first looked (set_memory_limit or the first check):
/// the program, its libraries and, under AddressSanitizer, its shadow memory. The guard
/// counts what is held beyond it.
inline std::uint64_t resident_at_start() {
    static const std::uint64_t start = resident_bytes();
    return start;
}

/// 80% of physical memory, or no limit when that is unknown.
inline std::uint64_t default_memory_limit() {
    const std::uint64_t phys = physical_memory_bytes();
    return phys ? phys / 5 * 4 : UINT64_MAX;
}

namespace detail {
inline std::atomic<std::uint64_t>& memory_limit_storage() {
    static std::atomic<std::uint64_t> limit{default_memory_limit()};
    return limit;
}
}  // namespace detail

/// The budget in bytes (UINT64_MAX: none).
inline std::uint64_t memory_limit() { return detail::memory_limit_storage().load(std::memory_order_relaxed); }
inline void set_memory_limit(std::uint64_t bytes) {
    (void)resident_at_start();
    detail::memory_limit_storage().store(bytes, std::memory_order_relaxed);
}

/// "4.6 MB", "812 KB", "17 B" (decimal units, as polyvol info prints memory).
inline std::string format_bytes(std::uint64_t bytes) {
    char s[32];
    if (bytes >= 1'000'000'000) std::snprintf(s, sizeof s, "%.1f GB", static_cast<double>(bytes) / 1e9);
    else if (bytes >= 1'000'000) std::snprintf(s, sizeof s, "%.1f MB", static_cast<double>(bytes) / 1e6);
    else if (bytes >= 1'000) std::snprintf(s, sizeof s, "%.1f KB", static_cast<double>(bytes) / 1e3);
    else std::snprintf(s, sizeof s, "%llu B", static_cast<unsigned long long>(bytes));
    return s;
}

/// a * b, saturating at UINT64_MAX (estimates from untrusted counts must not wrap).
inline std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
    if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
    return a * b;
}
inline std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

/// Throws polyvol::Error (naming `file` when given) when `bytes` more than what the process
/// holds resident now beyond resident_at_start() exceeds the budget; `what` says what would not fit, e.g. "the grid
/// bluntfinxyz (40 x 32 x 32 points)". What is held counts: a second structure built beside
/// a first must fit beside it. Temporaries the estimates leave out are not bounded (see
/// BENCHMARKS.md, "--max-memory against measured peaks").
inline void check_memory(std::uint64_t bytes, const std::string& what, const std::string& file = "") {
    const std::uint64_t limit = memory_limit();
    if (limit == UINT64_MAX) return;
    const std::uint64_t start = resident_at_start(), now = resident_bytes();
    const std::uint64_t held = now > start ? now - start : 0;
    if (saturating_add(bytes, held) <= limit) return;
    throw Error(what + " would need " + format_bytes(bytes) +
                    (held ? " beside the " + format_bytes(held) + " held" : std::string()) +
                    ", more than the memory limit of " + format_bytes(limit) +
                    " (--max-memory; default 80% of physical memory)",
                file);
}

}  // namespace polyvol
