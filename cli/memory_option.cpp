// SPDX-License-Identifier: MIT
#include "memory_option.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "polyvol/mesh/memory.hpp"

namespace polyvol::cli {

std::uint64_t parse_memory_size(const std::string& text) {
    const auto bad = [&] {
        return Error("--max-memory '" + text + "': give a size such as 500M, 2G or 80% (of physical memory)");
    };
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(number) || number <= 0) throw bad();
    std::string unit(end);
    for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    double scale = 0;
    if (unit.empty() || unit == "B") scale = 1;
    else if (unit == "K" || unit == "KB") scale = 1e3;
    else if (unit == "M" || unit == "MB") scale = 1e6;
    else if (unit == "G" || unit == "GB") scale = 1e9;
    else if (unit == "T" || unit == "TB") scale = 1e12;
    else if (unit == "KIB") scale = 1024.0;
    else if (unit == "MIB") scale = 1024.0 * 1024.0;
    else if (unit == "GIB") scale = 1024.0 * 1024.0 * 1024.0;
    else if (unit == "%") {
        const std::uint64_t phys = physical_memory_bytes();
        if (phys == 0) throw Error("--max-memory '" + text + "': physical memory is unknown here; give a size");
        if (number > 100) throw bad();
        scale = static_cast<double>(phys) / 100.0;
    } else {
        throw bad();
    }
    const double bytes = number * scale;
    if (bytes < 1 || bytes >= 18446744073709551616.0) throw bad();  // 2^64: a size must fit 64 bits
    return static_cast<std::uint64_t>(bytes);
}

void add_memory_option(CLI::App& app) {
    app.add_option_function<std::string>(
           "--max-memory", [](const std::string& s) { set_memory_limit(parse_memory_size(s)); },
           "Refuse inputs and images predicted to need more memory than this, beside what is already held "
           "(e.g. 4G, 500M, 50%; a guard from the big structures' sizes, not a bound on every "
           "temporary); default 80% of physical memory")
        ->type_name("SIZE");
    app.fallthrough();
}

}  // namespace polyvol::cli
