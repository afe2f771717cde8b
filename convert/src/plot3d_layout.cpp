// SPDX-License-Identifier: MIT
#include "plot3d_layout.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <optional>

#include "polyvol/mesh/handles.hpp"

namespace polyvol::plot3d {

namespace {

constexpr std::uint64_t max_points = invalid_index - 1;  // vertex indices are 32-bit
constexpr std::int64_t max_grids = 1 << 24;
constexpr std::int64_t max_vars = 1 << 16;
constexpr std::uint64_t max_padding_bytes = 512;  // one disk block, as the blunt fin Q file has

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
    return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max()
                                                             : a + b;
}

bool looks_like_text(std::span<const std::uint8_t> bytes) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
    bool digit = false;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t c = bytes[i];
        if ((c < 0x20 || c > 0x7e) && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v')
            return false;
        digit = digit || (c >= '0' && c <= '9');
    }
    return digit;
}

/// The endianness in which more of the first three values look like dimensions (then: are
/// smaller): the one to report a bad header in.
Endian likely_endian(std::span<const std::uint8_t> bytes) {
    struct Score {
        int plausible = 0;
        std::int64_t largest = 0;
    };
    auto score = [&](Endian e) {
        Score s;
        ByteCursor c(bytes, "", e);
        for (int n = 0; n < 3 && c.remaining() >= 4; ++n) {
            const std::int64_t v = c.read<std::int32_t>();
            s.plausible += v >= 1 && v <= (1 << 24);
            s.largest = std::max<std::int64_t>(s.largest, std::llabs(v));
        }
        return s;
    };
    const Score big = score(Endian::big), little = score(Endian::little);
    if (big.plausible != little.plausible)
        return big.plausible > little.plausible ? Endian::big : Endian::little;
    return big.largest <= little.largest ? Endian::big : Endian::little;
}

/// One way of reading the file: ASCII tokens, or the binary payload in one endianness,
/// whole or as the payloads of its Fortran records.
struct View {
    Plot3dLayout layout;
    ValueStream stream;
    std::size_t first_record = 0;  ///< bytes; 0 for whole files
};

struct Views {
    std::vector<View> views;
    std::optional<RecordScan> broken_chain;  ///< the likeliest record chain that broke
    bool record_evidence = false;            ///< some chain starts like a PLOT3D record file
};

Views make_views(std::span<const std::uint8_t> bytes, const std::string& path, bool ascii,
                 const Plot3dOptions& options) {
    Views out;
    if (ascii) {
        Plot3dLayout l;
        l.ascii = true;
        out.views.push_back({l, ValueStream(bytes, path, count_tokens(bytes)), 0});
        return out;
    }
    for (Endian e : {Endian::big, Endian::little}) {
        if (options.endian && *options.endian != e) continue;
        for (int marker : {0, 4, 8}) {
            if (options.fortran_records && *options.fortran_records != (marker != 0)) continue;
            if (marker != 0 && options.record_marker_bytes && *options.record_marker_bytes != marker)
                continue;
            std::vector<Segment> segments{{0, bytes.size(), 0}};
            if (marker != 0) {
                RecordScan scan = scan_records(bytes, e, marker);
                out.record_evidence = out.record_evidence || scan.plausible;
                if (!scan.complete) {
                    if (!out.broken_chain || (scan.plausible && !out.broken_chain->plausible))
                        out.broken_chain = std::move(scan);
                    continue;
                }
                segments = std::move(scan.segments);
            }
            Plot3dLayout l;
            l.endian = e;
            l.record_marker_bytes = marker;
            const std::size_t first = marker != 0 ? segments.front().size : 0;
            out.views.push_back({l, ValueStream(bytes, path, std::move(segments), e, 4), first});
        }
    }
    return out;
}

/// One layout tried on one view, with the header it reads.
struct Trial {
    Plot3dLayout layout;
    int ndim = 3;
    ValueStream stream;
    Header header;
};

/// Every combination of the aspects the options leave open, on every view.
std::vector<Trial> make_trials(const Views& views, Plot3dFileKind kind, const Plot3dOptions& options) {
    std::vector<Trial> trials;
    for (const View& v : views.views)
        for (int ndim : {3, 2})
            for (bool multi : {false, true}) {
                if (options.multi_grid && *options.multi_grid != multi) continue;
                // In a record file the first record says it: a grid count is 4 bytes alone.
                if (v.first_record != 0 && multi != (v.first_record == 4)) continue;
                for (int real : {4, 8}) {
                    if (options.real_bytes && *options.real_bytes != real) continue;
                    if (v.layout.ascii && real == 8) continue;  // the digits carry the precision
                    for (bool iblank : {false, true}) {
                        if (options.iblank && *options.iblank != iblank) continue;
                        if (kind != Plot3dFileKind::grid && iblank) continue;
                        Trial t{v.layout, ndim, v.stream, {}};
                        t.layout.multi_grid = multi;
                        t.layout.real_bytes = v.layout.ascii ? 8 : real;
                        t.layout.iblank = iblank;
                        if (!v.layout.ascii) t.stream.set_real_bytes(real);
                        t.header = parse_header(t.stream, ndim, t.layout, kind);
                        trials.push_back(std::move(t));
                    }
                }
            }
    return trials;
}

/// Whether the trial's data fits the file, exactly or with padding; sets `trailing`.
bool fits(const Trial& t, std::span<const std::uint8_t> bytes, bool record_evidence,
          std::uint64_t& trailing) {
    const std::uint64_t total = t.stream.total();
    if (!t.header.problem.empty() || t.header.blocks.empty() || t.header.expected > total) return false;
    trailing = total - t.header.expected;
    if (trailing == 0) return true;
    // Padding is zero bytes at the end of a whole binary file. Markers that look right
    // elsewhere make a whole-file reading with leftovers a coincidence, and a float64
    // file cut short would read as float32 with leftovers that are rarely all zero.
    if (t.layout.ascii || t.layout.record_marker_bytes != 0 || record_evidence) return false;
    if (trailing >= std::min(max_padding_bytes, t.header.largest_array)) return false;
    return std::all_of(bytes.end() - std::ptrdiff_t(trailing), bytes.end(),
                       [](std::uint8_t b) { return b == 0; });
}

std::string option_names(const std::vector<const Trial*>& tied) {
    const Plot3dLayout& a = tied.front()->layout;
    std::vector<std::string> names;
    auto differs = [&](auto field) {
        return std::any_of(tied.begin(), tied.end(),
                           [&](const Trial* t) { return field(t->layout) != field(a); });
    };
    if (differs([](const Plot3dLayout& l) { return l.endian; })) names.push_back("endian");
    if (differs([](const Plot3dLayout& l) { return l.record_marker_bytes != 0; }))
        names.push_back("fortran_records");
    if (differs([](const Plot3dLayout& l) { return l.record_marker_bytes; }))
        names.push_back("record_marker_bytes");
    if (differs([](const Plot3dLayout& l) { return l.multi_grid; })) names.push_back("multi_grid");
    if (differs([](const Plot3dLayout& l) { return l.real_bytes; })) names.push_back("real_bytes");
    if (differs([](const Plot3dLayout& l) { return l.iblank; })) names.push_back("iblank");
    if (differs([](const Plot3dLayout& l) { return l.ascii; })) names.push_back("ascii");
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "Plot3dOptions::" : ", Plot3dOptions::") + n;
    return s.empty() ? "more of Plot3dOptions" : s;
}

/// Nothing fits: says why, in the terms of the likeliest layout.
[[noreturn]] void explain_no_fit(const std::vector<Trial>& trials, const Views& views,
                                 std::span<const std::uint8_t> bytes, const std::string& path,
                                 Plot3dFileKind kind) {
    for (const Trial& t : trials) {
        std::uint64_t trailing = 0;
        if (t.ndim == 2 && fits(t, bytes, views.record_evidence, trailing) && trailing == 0)
            throw Error::at_byte("2D PLOT3D is not supported (the file reads as a 2D " +
                                     describe(t.layout, kind) + " file of " + describe_blocks(t.header, 2) +
                                     ")",
                                 path, 0);
    }
    if (views.broken_chain && views.broken_chain->plausible)
        throw Error::at_byte(views.broken_chain->problem, path, views.broken_chain->problem_offset);

    // Markers that chain make a record layout the likeliest; a whole header that the data
    // does not match explains more than a cut-off header.
    const bool chained = std::any_of(views.views.begin(), views.views.end(),
                                     [](const View& v) { return v.layout.record_marker_bytes != 0; });
    const Trial* closest = nullptr;
    std::uint64_t closest_gap = std::numeric_limits<std::uint64_t>::max();
    for (bool whole_header : {true, false}) {
        for (const Trial& t : trials) {
            if (t.ndim != 3 || !t.header.problem.empty() || t.header.blocks.empty() == whole_header) continue;
            if (chained && t.layout.record_marker_bytes == 0) continue;
            const std::uint64_t total = t.stream.total(), expected = t.header.expected;
            const std::uint64_t gap = expected > total ? expected - total : total - expected;
            if (gap < closest_gap) closest = &t, closest_gap = gap;
        }
        if (closest) break;
    }
    if (closest) {
        const ValueStream& s = closest->stream;
        const Header& h = closest->header;
        const std::string unit = s.ascii() ? " values" : " bytes";
        const std::string as = "as " + describe(closest->layout, kind) +
                               (h.blocks.empty() ? std::string() : " of " + describe_blocks(h, 3));
        if (h.expected > s.total())
            throw s.error_at(s.total(), "file ends early: " + as + " it needs " + std::to_string(h.expected) +
                                            unit + " of data, it has " + std::to_string(s.total()));
        throw s.error_at(h.expected, "the dimensions disagree with the file size: " + as + " it needs " +
                                         std::to_string(h.expected) + unit + ", " +
                                         std::to_string(s.total() - h.expected) + " more follow");
    }
    if (views.broken_chain && views.views.empty())  // records forced, and none chain
        throw Error::at_byte(views.broken_chain->problem, path, views.broken_chain->problem_offset);
    const Endian endian = likely_endian(bytes);
    const Trial* report = nullptr;
    for (const Trial& t : trials) {
        if (t.ndim != 3 || t.header.problem.empty()) continue;
        const bool preferred = t.layout.ascii || t.layout.endian == endian;
        if (!report || (preferred && !(report->layout.ascii || report->layout.endian == endian))) report = &t;
    }
    if (!report) throw Error::at_byte("not a PLOT3D file in any layout tried", path, 0);
    throw report->stream.error_at(
        report->header.problem_unit,
        "bad PLOT3D header (read as " + describe(report->layout, kind) + "): " + report->header.problem);
}

}  // namespace

std::string describe_dims(const BlockHeader& b, int ndim) {
    std::string s;
    for (int a = 0; a < ndim; ++a) s += (a ? " x " : "") + std::to_string(b.dims[std::size_t(a)]);
    if (b.nvar != 0) s += ", " + std::to_string(b.nvar) + " variables";
    return s;
}

Header parse_header(ValueStream& s, int ndim, const Plot3dLayout& layout, Plot3dFileKind kind) {
    Header h;
    s.rewind();
    const std::uint64_t I = s.int_units(), R = s.real_units();
    auto problem = [&](std::uint64_t unit, std::string what) {
        h.problem = std::move(what);
        h.problem_unit = unit;
        return h;
    };
    std::int64_t n_blocks = 1;
    if (layout.multi_grid) {
        if (s.remaining() < I) {
            h.expected = I;
            return h;
        }
        std::int32_t v = 0;
        try {
            s.read_ints(1, &v, "the grid count");
        } catch (const Error& e) {  // ASCII: not an integer
            return problem(0, e.message());
        }
        if (v < 1 || v > max_grids)
            return problem(0,
                           "grid count " + std::to_string(v) + ": must be 1 to " + std::to_string(max_grids));
        n_blocks = v;
    }
    const std::uint64_t per_block = std::uint64_t(ndim) + (kind == Plot3dFileKind::function ? 1 : 0);
    const std::uint64_t n_ints = std::uint64_t(n_blocks) * per_block;
    const std::uint64_t dims_unit = s.position();
    if (s.remaining() / I < n_ints) {
        h.expected = dims_unit + n_ints * I;
        return h;
    }
    std::vector<std::int32_t> dims(n_ints);
    try {
        s.read_ints(dims.size(), dims.data(), "the block dimensions");
    } catch (const Error& e) {  // ASCII: not an integer
        return problem(dims_unit, e.message());
    }
    h.data_unit = s.position();
    std::uint64_t expected = h.data_unit;
    for (std::int64_t b = 0; b < n_blocks; ++b) {
        BlockHeader bh;
        bh.dims_unit = dims_unit + std::uint64_t(b) * per_block * I;
        const std::int32_t* d = dims.data() + std::uint64_t(b) * per_block;
        bool positive = true;
        for (int a = 0; a < ndim; ++a) {
            bh.dims[std::size_t(a)] = d[a];
            positive = positive && d[a] > 0;
        }
        if (kind == Plot3dFileKind::function) bh.nvar = d[ndim];
        const std::string name =
            "block " + std::to_string(b + 1) + " has dimensions " + describe_dims(bh, ndim);
        if (!positive) return problem(bh.dims_unit, name + ": each must be positive");
        std::uint64_t n = 1;
        for (int a = 0; a < ndim && n <= max_points; ++a) n *= std::uint64_t(d[a]);  // < 2^63
        if (n > max_points)
            return problem(bh.dims_unit, name + ": more than " + std::to_string(max_points) + " points");
        if (kind == Plot3dFileKind::function && (bh.nvar < 1 || bh.nvar > max_vars))
            return problem(bh.dims_unit,
                           name + ": the variable count must be 1 to " + std::to_string(max_vars));
        bh.points = n;
        h.largest_array = std::max(h.largest_array, n * R);
        std::uint64_t units = 0;
        switch (kind) {
            case Plot3dFileKind::grid: units = n * (std::uint64_t(ndim) * R + (layout.iblank ? I : 0)); break;
            case Plot3dFileKind::q: units = 4 * R + (std::uint64_t(ndim) + 2) * n * R; break;
            case Plot3dFileKind::function: units = std::uint64_t(bh.nvar) * n * R; break;
        }
        expected = saturating_add(expected, units);
        h.blocks.push_back(bh);
    }
    h.expected = expected;
    return h;
}

std::string describe_blocks(const Header& h, int ndim) {
    if (h.blocks.size() == 1) return describe_dims(h.blocks[0], ndim);
    std::string s = std::to_string(h.blocks.size()) + " blocks: ";
    for (std::size_t b = 0; b < h.blocks.size() && b < 4; ++b)
        s += (b ? ", " : "") + describe_dims(h.blocks[b], ndim);
    return h.blocks.size() > 4 ? s + ", ..." : s;
}

Detection detect(std::span<const std::uint8_t> bytes, const std::string& path, Plot3dFileKind kind,
                 const Plot3dOptions& options) {
    if (bytes.empty()) throw Error::at_byte("the file is empty", path, 0);
    if (options.real_bytes && *options.real_bytes != 4 && *options.real_bytes != 8)
        throw Error("Plot3dOptions::real_bytes must be 4 or 8, not " + std::to_string(*options.real_bytes),
                    path);
    if (options.record_marker_bytes && *options.record_marker_bytes != 4 && *options.record_marker_bytes != 8)
        throw Error("Plot3dOptions::record_marker_bytes must be 4 or 8, not " +
                        std::to_string(*options.record_marker_bytes),
                    path);

    const bool ascii = options.ascii ? *options.ascii : looks_like_text(bytes);
    const Views views = make_views(bytes, path, ascii, options);
    std::vector<Trial> trials = make_trials(views, kind, options);

    // The 3D fit with the fewest trailing bytes; a tie is the user's to break.
    std::vector<const Trial*> tied;
    std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
    for (const Trial& t : trials) {
        std::uint64_t trailing = 0;
        if (t.ndim != 3 || !fits(t, bytes, views.record_evidence, trailing) || trailing > best) continue;
        if (trailing < best) tied.clear();
        best = trailing;
        tied.push_back(&t);
    }
    if (tied.empty()) explain_no_fit(trials, views, bytes, path, kind);
    if (tied.size() > 1) {
        std::string list;
        for (const Trial* t : tied) list += (list.empty() ? "" : "; ") + describe(t->layout, kind);
        throw Error("the file fits several PLOT3D layouts equally well (" + list + "); choose with " +
                        option_names(tied),
                    path);
    }
    Trial& t = trials[std::size_t(tied.front() - trials.data())];
    Header h = parse_header(t.stream, 3, t.layout, kind);  // leaves the stream at the data
    return Detection{t.layout, std::move(t.stream), std::move(h), best};
}

}  // namespace polyvol::plot3d

namespace polyvol {

std::string describe(const Plot3dLayout& l, Plot3dFileKind kind) {
    std::string s;
    if (l.ascii) {
        s = "ASCII";
    } else {
        s = l.endian == Endian::big ? "big-endian" : "little-endian";
        s += l.record_marker_bytes == 0
                 ? ", whole file"
                 : ", Fortran records (int" + std::to_string(8 * l.record_marker_bytes) + " markers)";
    }
    s += l.multi_grid ? ", multi-grid" : ", single grid";
    if (!l.ascii) s += l.real_bytes == 8 ? ", float64" : ", float32";
    if (kind == Plot3dFileKind::grid) s += l.iblank ? ", IBLANK" : ", no IBLANK";
    return s;
}

}  // namespace polyvol
