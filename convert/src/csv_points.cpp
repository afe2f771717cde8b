// SPDX-License-Identifier: MIT
// Point sets from CSV and TetGen .node files, read line by line with std::from_chars.
#include "polyvol/convert/csv_points.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <set>
#include <cmath>
#include <string_view>

#include "polyvol/convert/file_io.hpp"

namespace polyvol {

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

/// Calls line(text, number) for every line (1-based numbers), without its end.
template <class F>
void for_each_line(std::string_view text, F&& line) {
    std::uint64_t number = 0;
    while (!text.empty()) {
        const std::size_t end = text.find('\n');
        const std::string_view l = text.substr(0, end);
        ++number;
        if (!line(l, number)) return;
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
}

bool parse_double(std::string_view s, double& out) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string lower(std::string_view s) {
    std::string r(s);
    std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return r;
}

std::vector<std::string_view> words(std::string_view l) {
    std::vector<std::string_view> w;
    std::size_t p = 0;
    while (p < l.size()) {
        while (p < l.size() && std::isspace(static_cast<unsigned char>(l[p]))) ++p;
        std::size_t e = p;
        while (e < l.size() && !std::isspace(static_cast<unsigned char>(l[e]))) ++e;
        if (e > p) w.push_back(l.substr(p, e - p));
        p = e;
    }
    return w;
}

}  // namespace

std::vector<PointScalars> PointSet::scalars() const {
    std::vector<PointScalars> s;
    for (std::size_t k = 0; k < names.size(); ++k) s.push_back({names[k], values[k]});
    return s;
}

PointSet read_csv_points(const std::string& path) {
    const auto bytes = read_file_bytes(path);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    PointSet set;
    bool header = false;
    std::vector<double> row;
    for_each_line(text, [&](std::string_view l, std::uint64_t number) {
        l = trim(l);
        if (l.empty() || l.front() == '#') return true;
        std::vector<std::string_view> fields;
        for (std::size_t p = 0;;) {
            const std::size_t comma = l.find(',', p);
            fields.push_back(trim(l.substr(p, comma == std::string_view::npos ? std::string_view::npos : comma - p)));
            if (comma == std::string_view::npos) break;
            p = comma + 1;
        }
        if (!header) {
            if (fields.size() < 3 || lower(fields[0]) != "x" || lower(fields[1]) != "y" || lower(fields[2]) != "z")
                throw Error::at_line("the header must start with x,y,z (then the value names)", path, number);
            std::set<std::string_view> seen;
            for (std::size_t k = 3; k < fields.size(); ++k) {
                if (fields[k].empty()) throw Error::at_line("value " + std::to_string(k - 2) + " has no name", path, number);
                if (!seen.insert(fields[k]).second)
                    throw Error::at_line("value name '" + std::string(fields[k]) + "' appears twice", path, number);
                set.names.emplace_back(fields[k]);
            }
            set.values.resize(set.names.size());
            row.resize(fields.size());
            header = true;
            return true;
        }
        if (fields.size() != row.size())
            throw Error::at_line("expected " + std::to_string(row.size()) + " fields, found " +
                                     std::to_string(fields.size()), path, number);
        for (std::size_t k = 0; k < fields.size(); ++k)
            if (!parse_double(fields[k], row[k]))
                throw Error::at_line("field " + std::to_string(k + 1) + " is not a number: '" +
                                         std::string(fields[k]) + "'", path, number);
        set.positions.push_back({row[0], row[1], row[2]});
        for (std::size_t k = 3; k < row.size(); ++k) set.values[k - 3].push_back(row[k]);
        return true;
    });
    if (!header) throw Error("no header line x,y,z,...", path);
    return set;
}

PointSet read_node_points(const std::string& path) {
    const auto bytes = read_file_bytes(path);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    PointSet set;
    std::size_t n = 0, n_attr = 0, n_markers = 0, read = 0;
    bool counts = false;
    std::vector<std::string> comment_names;
    constexpr std::string_view names_comment = "# polyvol attributes:";
    for_each_line(text, [&](std::string_view l, std::uint64_t number) {
        if (l.substr(0, names_comment.size()) == names_comment) {
            for (auto w : words(l.substr(names_comment.size()))) {
                const std::size_t open = w.rfind('(');
                const std::string name(w.substr(0, open));
                const char kind = open != std::string_view::npos && open + 1 < w.size() ? w[open + 1] : 'd';
                if (kind == 'v')
                    for (const char* c : {"_x", "_y", "_z"}) comment_names.push_back(name + c);
                else
                    comment_names.push_back(name);
            }
        }
        if (const auto hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
        const auto w = words(l);
        if (w.empty()) return true;
        std::vector<double> v(w.size());
        for (std::size_t k = 0; k < w.size(); ++k)
            if (!parse_double(w[k], v[k]))
                throw Error::at_line("not a number: '" + std::string(w[k]) + "'", path, number);
        if (!counts) {
            if (w.size() < 2 || v[1] != 3.0 || v[0] < 0)
                throw Error::at_line("the first line must be '<points> 3 [<attributes> [<markers>]]'", path, number);
            // Whole numbers no larger than the file could hold, before anything is sized by them.
            auto count_of = [&](std::size_t k, const char* what, double most) {
                const double c = v[k];
                if (!(c >= 0 && c <= most && c == std::floor(c)))
                    throw Error::at_line(std::string(what) + " " + std::string(w[k]) +
                                             " is not a whole number from 0 to " + std::to_string(std::size_t(most)),
                                         path, number);
                return static_cast<std::size_t>(c);
            };
            n = count_of(0, "point count", static_cast<double>(bytes.size()));
            n_attr = w.size() > 2 ? count_of(2, "attribute count", 1000) : 0;
            n_markers = w.size() > 3 ? count_of(3, "marker count", 1000) : 0;
            set.values.resize(n_attr);
            for (std::size_t k = 0; k < n_attr; ++k)
                set.names.push_back(comment_names.size() == n_attr ? comment_names[k] : "attribute_" + std::to_string(k));
            set.positions.reserve(n);
            counts = true;
            return true;
        }
        if (w.size() != 4 + n_attr + (n_markers > 0 ? 1 : 0))
            throw Error::at_line("expected " + std::to_string(4 + n_attr + (n_markers > 0 ? 1 : 0)) +
                                     " numbers on a point line, found " + std::to_string(w.size()), path, number);
        set.positions.push_back({v[1], v[2], v[3]});
        for (std::size_t k = 0; k < n_attr; ++k) set.values[k].push_back(v[4 + k]);
        return ++read < n;
    });
    if (!counts) throw Error("no count line in the .node file", path);
    if (read != n)
        throw Error("the .node file ends after " + std::to_string(read) + " of " + std::to_string(n) + " points", path);
    return set;
}

std::size_t merge_repeated_points(PointSet& set) {
    const auto& p = set.positions;
    std::vector<std::uint32_t> order(p.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        if (p[a].x != p[b].x) return p[a].x < p[b].x;
        if (p[a].y != p[b].y) return p[a].y < p[b].y;
        if (p[a].z != p[b].z) return p[a].z < p[b].z;
        return a < b;  // the first in input order leads its group
    });
    std::vector<std::uint8_t> keep(p.size(), 1);
    for (std::size_t i = 1; i < order.size(); ++i)
        if (p[order[i]] == p[order[i - 1]]) keep[order[i]] = 0;
    std::size_t out = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!keep[i]) continue;
        set.positions[out] = set.positions[i];
        for (auto& v : set.values) v[out] = v[i];
        ++out;
    }
    const std::size_t removed = set.positions.size() - out;
    set.positions.resize(out);
    for (auto& v : set.values) v.resize(out);
    return removed;
}

PointSet grid_points(const Grid& grid) {
    PointSet set;
    set.positions = grid.positions;
    for (const auto& [name, array] : grid.vertex_properties.all()) {
        if (const auto* d = std::get_if<std::vector<double>>(&array)) {
            set.names.push_back(name);
            set.values.push_back(*d);
        } else if (const auto* v = std::get_if<std::vector<glm::dvec3>>(&array)) {
            for (int c = 0; c < 3; ++c) {
                set.names.push_back(name + (c == 0 ? "_x" : c == 1 ? "_y" : "_z"));
                std::vector<double> values(v->size());
                for (std::size_t i = 0; i < v->size(); ++i) values[i] = (*v)[i][c];
                set.values.push_back(std::move(values));
            }
        }
    }
    return set;
}

}  // namespace polyvol
