// SPDX-License-Identifier: MIT
#include "polyvol/convert/cgns.hpp"
#include "polyvol/convert/notes.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <unordered_map>

#include <cgnslib.h>

#include "byte_buffer.hpp"
#include "cell_codes.hpp"
#include "fields.hpp"
#include "shared_library.hpp"

#if CGNS_VERSION < 3400
#error "polyvol needs CGNS 3.4 or later (cg_poly_elements_read)"
#endif

namespace polyvol {

namespace {

/// The SIDS names of the fields polyvol's PLOT3D reader names (Q file and what it derives).
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> sids_names{{
    {"Density", "density"},
    {"Momentum", "momentum"},
    {"EnergyStagnationDensity", "energy"},
    {"Velocity", "velocity"},
    {"VelocityMagnitude", "velocity_magnitude"},
    {"Pressure", "pressure"},
    {"Mach", "mach"},
    {"Iblank", "iblank"},
}};
std::string from_sids(const std::string& name) {
    for (const auto& [s, p] : sids_names)
        if (s == name) return std::string(p);
    return name;
}
/// The SIDS name suffixes of a field's components: a full tensor row by row, a symmetric
/// one in VTK's order, a vector.
constexpr std::string_view full_tensor_suffixes[] = {"XX", "XY", "XZ", "YX", "YY", "YZ", "ZX", "ZY", "ZZ"};
constexpr std::string_view symmetric_tensor_suffixes[] = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
constexpr std::string_view vector_suffixes[] = {"X", "Y", "Z"};

/// The SIDS name suffix of component k of a field of n components (one component: none).
std::string_view component_suffix(int n, int k) {
    switch (n) {
        case 3: return vector_suffixes[k];
        case 6: return symmetric_tensor_suffixes[k];
        case 9: return full_tensor_suffixes[k];
        default: return "";
    }
}

std::string to_sids(const std::string& name) {
    for (const auto& [s, p] : sids_names)
        if (p == name) return std::string(s);
    return name;
}

/// libcgns's entry points that polyvol calls, bound when the first CGNS file is read or
/// written (shared_library.hpp says why).
struct CgnsApi {
    decltype(&::cg_ElementDataSize) element_data_size;
    decltype(&::cg_ElementTypeName) element_type_name;
    decltype(&::cg_GridLocationName) grid_location_name;
    decltype(&::cg_array_info) array_info;
    decltype(&::cg_array_read_as) array_read_as;
    decltype(&::cg_base_read) base_read;
    decltype(&::cg_base_write) base_write;
    decltype(&::cg_close) close;
    decltype(&::cg_coord_read) coord_read;
    decltype(&::cg_coord_write) coord_write;
    decltype(&::cg_dataclass_write) dataclass_write;
    decltype(&::cg_elements_partial_read) elements_partial_read;
    decltype(&::cg_field_info) field_info;
    decltype(&::cg_field_read) field_read;
    decltype(&::cg_field_write) field_write;
    decltype(&::cg_get_error) get_error;
    decltype(&::cg_goto) go_to;
    decltype(&::cg_narrays) narrays;
    decltype(&::cg_nbases) nbases;
    decltype(&::cg_nfields) nfields;
    decltype(&::cg_nholes) nholes;
    decltype(&::cg_npe) npe;
    decltype(&::cg_nsections) nsections;
    decltype(&::cg_nsols) nsols;
    decltype(&::cg_nsubregs) nsubregs;
    decltype(&::cg_nzones) nzones;
    decltype(&::cg_open) open;
    decltype(&::cg_poly_elements_read) poly_elements_read;
    decltype(&::cg_poly_section_write) poly_section_write;
    decltype(&::cg_section_read) section_read;
    decltype(&::cg_section_write) section_write;
    decltype(&::cg_set_file_type) set_file_type;
    decltype(&::cg_sol_info) sol_info;
    decltype(&::cg_sol_ptset_info) sol_ptset_info;
    decltype(&::cg_sol_size) sol_size;
    decltype(&::cg_sol_write) sol_write;
    decltype(&::cg_subreg_info) subreg_info;
    decltype(&::cg_subreg_ptset_read) subreg_ptset_read;
    decltype(&::cg_zone_read) zone_read;
    decltype(&::cg_zone_type) zone_type;
    decltype(&::cg_zone_write) zone_write;
    std::string error;  // why the library cannot be used; empty when it can
};

const CgnsApi& cgns_api(const std::string& path) {
    static const CgnsApi api = [] {
        detail::SharedLibrary lib(POLYVOL_CGNS_SONAME, "libcgns3.4");
        CgnsApi a;
        lib.bind(a.element_data_size, "cg_ElementDataSize");
        lib.bind(a.element_type_name, "cg_ElementTypeName");
        lib.bind(a.grid_location_name, "cg_GridLocationName");
        lib.bind(a.array_info, "cg_array_info");
        lib.bind(a.array_read_as, "cg_array_read_as");
        lib.bind(a.base_read, "cg_base_read");
        lib.bind(a.base_write, "cg_base_write");
        lib.bind(a.close, "cg_close");
        lib.bind(a.coord_read, "cg_coord_read");
        lib.bind(a.coord_write, "cg_coord_write");
        lib.bind(a.dataclass_write, "cg_dataclass_write");
        lib.bind(a.elements_partial_read, "cg_elements_partial_read");
        lib.bind(a.field_info, "cg_field_info");
        lib.bind(a.field_read, "cg_field_read");
        lib.bind(a.field_write, "cg_field_write");
        lib.bind(a.get_error, "cg_get_error");
        lib.bind(a.go_to, "cg_goto");
        lib.bind(a.narrays, "cg_narrays");
        lib.bind(a.nbases, "cg_nbases");
        lib.bind(a.nfields, "cg_nfields");
        lib.bind(a.nholes, "cg_nholes");
        lib.bind(a.npe, "cg_npe");
        lib.bind(a.nsections, "cg_nsections");
        lib.bind(a.nsols, "cg_nsols");
        lib.bind(a.nsubregs, "cg_nsubregs");
        lib.bind(a.nzones, "cg_nzones");
        lib.bind(a.open, "cg_open");
        lib.bind(a.poly_elements_read, "cg_poly_elements_read");
        lib.bind(a.poly_section_write, "cg_poly_section_write");
        lib.bind(a.section_read, "cg_section_read");
        lib.bind(a.section_write, "cg_section_write");
        lib.bind(a.set_file_type, "cg_set_file_type");
        lib.bind(a.sol_info, "cg_sol_info");
        lib.bind(a.sol_ptset_info, "cg_sol_ptset_info");
        lib.bind(a.sol_size, "cg_sol_size");
        lib.bind(a.sol_write, "cg_sol_write");
        lib.bind(a.subreg_info, "cg_subreg_info");
        lib.bind(a.subreg_ptset_read, "cg_subreg_ptset_read");
        lib.bind(a.zone_read, "cg_zone_read");
        lib.bind(a.zone_type, "cg_zone_type");
        lib.bind(a.zone_write, "cg_zone_write");
        a.error = lib.error();
        return a;
    }();
    if (!api.error.empty()) throw Error("CGNS " + api.error, path);
    return api;
}

/// An open CGNS file, closed on every path out.
class CgnsFile {
public:
    CgnsFile(const std::string& path, int mode, const std::string& error_file) : cg(cgns_api(error_file)), file_(error_file) {
        if (cg.open(path.c_str(), mode, &fn_) != CG_OK) {
            fn_ = -1;
            throw Error(std::string("cannot open as CGNS: ") + cg.get_error(), file_);
        }
    }
    ~CgnsFile() { close(); }
    CgnsFile(const CgnsFile&) = delete;
    CgnsFile& operator=(const CgnsFile&) = delete;
    int fn() const { return fn_; }
    /// Closes now, reporting a failure (writing: the data reaches the disk here).
    void close_checked() {
        const int fn = fn_;
        fn_ = -1;
        if (fn >= 0 && cg.close(fn) != CG_OK) throw Error(std::string("closing: ") + cg.get_error(), file_);
    }
    /// Throws naming the file and `where` when a CGNS call failed.
    void check(int ier, const std::string& where) const {
        if (ier != CG_OK) throw Error(where + ": " + cg.get_error(), file_);
    }
    [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw Error(where + ": " + what, file_); }
    const std::string& file() const { return file_; }

    const CgnsApi& cg;

private:
    void close() {
        if (fn_ >= 0) cg.close(fn_);
        fn_ = -1;
    }
    int fn_ = -1;
    std::string file_;
};

/// A CGNS element type as polyvol reads it: a volume cell (by its corners), a lower
/// dimensional element that is skipped, or one of the polymorphic kinds.
struct ElementKind {
    enum Kind { volume, lower, mixed, ngon, nface, unknown } kind = unknown;
    detail::FileCellType cell{};
};
ElementKind element_kind(const CgnsApi& cg, CGNS_ENUMT(ElementType_t) t) {
    using detail::FileCellType;
    ElementKind k;
    auto cell = [&](CellType type, bool quadratic) {  // the node count is the library's (cg_npe)
        int npe = 0;
        cg.npe(t, &npe);
        k.kind = ElementKind::volume;
        k.cell = FileCellType{type, npe, quadratic};
    };
    switch (t) {
        case CGNS_ENUMV(TETRA_4): cell(CellType::tetrahedron, false); break;
        case CGNS_ENUMV(TETRA_10): cell(CellType::tetrahedron, true); break;
        case CGNS_ENUMV(TETRA_16): cell(CellType::tetrahedron, true); break;
        case CGNS_ENUMV(TETRA_20): cell(CellType::tetrahedron, true); break;
        case CGNS_ENUMV(PYRA_5): cell(CellType::pyramid, false); break;
        case CGNS_ENUMV(PYRA_13): cell(CellType::pyramid, true); break;
        case CGNS_ENUMV(PYRA_14): cell(CellType::pyramid, true); break;
        case CGNS_ENUMV(PYRA_21): cell(CellType::pyramid, true); break;
        case CGNS_ENUMV(PYRA_29): cell(CellType::pyramid, true); break;
        case CGNS_ENUMV(PYRA_30): cell(CellType::pyramid, true); break;
        case CGNS_ENUMV(PENTA_6): cell(CellType::wedge, false); break;
        case CGNS_ENUMV(PENTA_15): cell(CellType::wedge, true); break;
        case CGNS_ENUMV(PENTA_18): cell(CellType::wedge, true); break;
        case CGNS_ENUMV(PENTA_24): cell(CellType::wedge, true); break;
        case CGNS_ENUMV(PENTA_38): cell(CellType::wedge, true); break;
        case CGNS_ENUMV(PENTA_40): cell(CellType::wedge, true); break;
        case CGNS_ENUMV(HEXA_8): cell(CellType::hexahedron, false); break;
        case CGNS_ENUMV(HEXA_20): cell(CellType::hexahedron, true); break;
        case CGNS_ENUMV(HEXA_27): cell(CellType::hexahedron, true); break;
        case CGNS_ENUMV(HEXA_32): cell(CellType::hexahedron, true); break;
        case CGNS_ENUMV(HEXA_56): cell(CellType::hexahedron, true); break;
        case CGNS_ENUMV(HEXA_64): cell(CellType::hexahedron, true); break;
        case CGNS_ENUMV(NODE):
        case CGNS_ENUMV(BAR_2):
        case CGNS_ENUMV(BAR_3):
        case CGNS_ENUMV(BAR_4):
        case CGNS_ENUMV(TRI_3):
        case CGNS_ENUMV(TRI_6):
        case CGNS_ENUMV(TRI_9):
        case CGNS_ENUMV(TRI_10):
        case CGNS_ENUMV(QUAD_4):
        case CGNS_ENUMV(QUAD_8):
        case CGNS_ENUMV(QUAD_9):
        case CGNS_ENUMV(QUAD_12):
        case CGNS_ENUMV(QUAD_16): k.kind = ElementKind::lower; break;
        case CGNS_ENUMV(MIXED): k.kind = ElementKind::mixed; break;
        case CGNS_ENUMV(NGON_n): k.kind = ElementKind::ngon; break;
        case CGNS_ENUMV(NFACE_n): k.kind = ElementKind::nface; break;
        default: break;
    }
    return k;
}

CGNS_ENUMT(ElementType_t) cgns_type(CellType t) {
    switch (t) {
        case CellType::tetrahedron: return CGNS_ENUMV(TETRA_4);
        case CellType::hexahedron: return CGNS_ENUMV(HEXA_8);
        case CellType::wedge: return CGNS_ENUMV(PENTA_6);
        case CellType::pyramid: return CGNS_ENUMV(PYRA_5);
        case CellType::polyhedron: break;
    }
    return CGNS_ENUMV(NFACE_n);
}

/// A section as read, before its cells are collected in element-number order.
struct Section {
    std::string name;
    ElementKind kind;
    cgsize_t start = 0, end = 0;
    std::vector<cgsize_t> conn;
    std::vector<cgsize_t> offsets;  ///< MIXED, NGON_n, NFACE_n
    int index = 0;                  ///< the section's number, for one type of cell (read later)
};

class ZoneReader {
public:
    ZoneReader(const CgnsFile& f, int B, int Z, std::string where) : f_(f), B_(B), Z_(Z), where_(std::move(where)) {}

    MeshData read(std::string name, bool structured, const cgsize_t* size) {
        std::vector<glm::dvec3> positions = coordinates(structured, size);
        std::vector<detail::FileField> fields = solutions(structured, size);
        MeshData m;
        if (structured) {
            const std::array<Index, 3> dims{static_cast<Index>(size[0]), static_cast<Index>(size[1]),
                                            static_cast<Index>(size[2])};
            std::vector<std::int32_t> iblank = take_iblank(fields);
            subregion_iblank(size, iblank);
            const std::vector<std::size_t> kept = detail::unblanked_cells(dims, iblank);
            try {
                m = make_curvilinear_mesh(std::move(name), dims, std::move(positions), std::move(iblank));
            } catch (const Error& e) {
                f_.fail(where_, e.message());
            }
            detail::attach_fields(m.vertex_properties, m.cell_properties, fields, f_.file(), kept);
        } else {
            const std::size_t n_cells_declared = static_cast<std::size_t>(size[1]);
            CellArrays cells = elements(positions.size());
            if (cells.size() != n_cells_declared)
                f_.fail(where_, "the zone declares " + std::to_string(n_cells_declared) + " cells, its sections hold " +
                                    std::to_string(cells.size()) + " volume elements");
            note_subregions(0);
            m = detail::make_mesh_data(std::move(name), std::move(positions), std::move(cells));
            detail::attach_fields(m.vertex_properties, m.cell_properties, fields, f_.file());
            if (skipped_) m.attributes["cgns:skipped_boundary_elements"] = static_cast<double>(skipped_);
        }
        if (skipped_)
            note(f_.file(), where_ + ": " + std::to_string(skipped_) + " boundary (2D) and 1D elements skipped");
        detail::note_quadratic_cells(f_.file(), quadratic_);
        return m;
    }

private:
    std::vector<glm::dvec3> coordinates(bool structured, const cgsize_t* size) {
        const std::size_t n = structured ? static_cast<std::size_t>(size[0]) * size[1] * size[2]
                                         : static_cast<std::size_t>(size[0]);
        cgsize_t rmin[3] = {1, 1, 1}, rmax[3] = {size[0], structured ? size[1] : 1, structured ? size[2] : 1};
        // Before anything is allocated for the zone's size: libcgns checks the coordinate
        // arrays' sizes against it when it opens the file, but not that there are any.
        if (f_.cg.go_to(f_.fn(), B_, "Zone_t", Z_, "GridCoordinates_t", 1, "end") != CG_OK)
            f_.fail(where_ + " GridCoordinates",
                    "missing: the zone declares " + std::to_string(n) + " vertices and stores no coordinates");
        std::vector<glm::dvec3> positions(n);
        std::vector<double> c(n);
        static constexpr const char* names[] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
        for (int k = 0; k < 3; ++k) {
            f_.check(f_.cg.coord_read(f_.fn(), B_, Z_, names[k], CGNS_ENUMV(RealDouble), rmin, rmax, c.data()),
                     where_ + " " + names[k]);
            for (std::size_t i = 0; i < n; ++i) positions[i][k] = c[i];
        }
        return positions;
    }

    /// Vertex and CellCenter fields of every FlowSolution; X/Y/Z triples as vectors, the
    /// XX .. ZZ of a tensor as one field of 9 or 6 components.
    std::vector<detail::FileField> solutions(bool structured, const cgsize_t* size) {
        const std::size_t n_vertices = structured ? static_cast<std::size_t>(size[0]) * size[1] * size[2]
                                                  : static_cast<std::size_t>(size[0]);
        const std::size_t n_cells = structured ? static_cast<std::size_t>(size[3]) * size[4] * size[5]
                                               : static_cast<std::size_t>(size[1]);
        int nsols = 0;
        f_.check(f_.cg.nsols(f_.fn(), B_, Z_, &nsols), where_);
        std::vector<detail::FileField> out;
        for (int S = 1; S <= nsols; ++S) {
            char sol_name[33] = {};
            CGNS_ENUMT(GridLocation_t) loc;
            f_.check(f_.cg.sol_info(f_.fn(), B_, Z_, S, sol_name, &loc), where_ + " FlowSolution " + std::to_string(S));
            const std::string sw = where_ + " FlowSolution '" + sol_name + "'";
            CGNS_ENUMT(PointSetType_t) ptset;
            cgsize_t npnts = 0;
            f_.check(f_.cg.sol_ptset_info(f_.fn(), B_, Z_, S, &ptset, &npnts), sw);
            if (loc != CGNS_ENUMV(Vertex) && loc != CGNS_ENUMV(CellCenter)) {
                note(f_.file(), sw + ": at " + f_.cg.grid_location_name(loc) + ", neither Vertex nor CellCenter; not read");
                continue;
            }
            if (ptset != CGNS_ENUMV(PointSetTypeNull)) {
                note(f_.file(), sw + ": a point-set solution; not read");
                continue;
            }
            const bool on_cells = loc == CGNS_ENUMV(CellCenter);
            const std::size_t n = on_cells ? n_cells : n_vertices;
            int data_dim = 0;
            cgsize_t dim_vals[3] = {0, 0, 0};
            f_.check(f_.cg.sol_size(f_.fn(), B_, Z_, S, &data_dim, dim_vals), sw);
            std::size_t stored = 1;
            for (int d = 0; d < data_dim; ++d) stored *= static_cast<std::size_t>(dim_vals[d]);
            if (stored != n) {  // rind planes
                note(f_.file(), sw + ": " + std::to_string(stored) + " values for " + std::to_string(n) +
                                    (on_cells ? " cells" : " vertices") + " (rind planes); not read");
                continue;
            }
            cgsize_t rmin[3] = {1, 1, 1}, rmax[3] = {1, 1, 1};
            for (int d = 0; d < data_dim && d < 3; ++d) rmax[d] = dim_vals[d];
            int nfields = 0;
            f_.check(f_.cg.nfields(f_.fn(), B_, Z_, S, &nfields), sw);
            std::vector<detail::FileField> sol;
            for (int F = 1; F <= nfields; ++F) {
                char field_name[33] = {};
                CGNS_ENUMT(DataType_t) type;
                f_.check(f_.cg.field_info(f_.fn(), B_, Z_, S, F, &type, field_name), sw + " field " + std::to_string(F));
                detail::FileField ff;
                ff.name = field_name;
                ff.on_cells = on_cells;
                ff.integer = type == CGNS_ENUMV(Integer) || type == CGNS_ENUMV(LongInteger);
                ff.values.resize(n);
                f_.check(f_.cg.field_read(f_.fn(), B_, Z_, S, field_name, CGNS_ENUMV(RealDouble), rmin, rmax, ff.values.data()),
                         sw + " field '" + ff.name + "'");
                sol.push_back(std::move(ff));
            }
            group_components(sol);
            for (detail::FileField& ff : sol) {
                ff.name = from_sids(ff.name);
                const bool taken = std::any_of(out.begin(), out.end(), [&](const detail::FileField& o) {
                    return o.name == ff.name && o.on_cells == ff.on_cells;
                });
                if (taken) ff.name = std::string(sol_name) + ":" + ff.name;  // the same field in several solutions
                out.push_back(std::move(ff));
            }
        }
        return out;
    }

    /// The SIDS components of a field, one name suffix each: AXX .. AZZ (a full tensor, row
    /// by row), AXX AYY AZZ AXY AYZ AXZ (a symmetric one, in VTK's order), AX AY AZ.
    static void group_components(std::vector<detail::FileField>& sol) {
        for (const std::span<const std::string_view> suffixes :
             {std::span<const std::string_view>(full_tensor_suffixes), std::span<const std::string_view>(symmetric_tensor_suffixes),
              std::span<const std::string_view>(vector_suffixes)})
            group(sol, suffixes);
    }

    /// Every set of scalar fields P+suffixes[0], P+suffixes[1], ... (all of them, in one
    /// solution) -> one field P of that many components.
    static void group(std::vector<detail::FileField>& sol, std::span<const std::string_view> suffixes) {
        std::vector<detail::FileField> out;
        std::vector<bool> used(sol.size(), false);
        const std::string_view first = suffixes[0];
        for (std::size_t i = 0; i < sol.size(); ++i) {
            if (used[i]) continue;
            const std::string& n = sol[i].name;
            if (sol[i].n_components == 1 && n.size() > first.size() && n.ends_with(first)) {
                const std::string prefix = n.substr(0, n.size() - first.size());
                std::vector<std::size_t> at;
                for (std::string_view suffix : suffixes)
                    for (std::size_t j = 0; j < sol.size(); ++j)
                        if (!used[j] && sol[j].n_components == 1 && sol[j].on_cells == sol[i].on_cells &&
                            sol[j].name.size() == prefix.size() + suffix.size() && sol[j].name.starts_with(prefix) &&
                            sol[j].name.ends_with(suffix)) {
                            at.push_back(j);
                            break;
                        }
                if (at.size() == suffixes.size()) {
                    const std::size_t nc = suffixes.size(), ne = sol[i].values.size();
                    detail::FileField v;
                    v.name = prefix;
                    v.on_cells = sol[i].on_cells;
                    v.n_components = static_cast<int>(nc);
                    v.values.resize(ne * nc);
                    for (std::size_t k = 0; k < nc; ++k) {
                        for (std::size_t e = 0; e < ne; ++e) v.values[nc * e + k] = sol[at[k]].values[e];
                        used[at[k]] = true;
                    }
                    out.push_back(std::move(v));
                    continue;
                }
            }
            used[i] = true;
            out.push_back(std::move(sol[i]));
        }
        sol = std::move(out);
    }

    void note_subregions(int read) const {
        int nsub = 0;
        f_.check(f_.cg.nsubregs(f_.fn(), B_, Z_, &nsub), where_);
        if (nsub > read)
            note(f_.file(), where_ + ": " + std::to_string(nsub - read) + " ZoneSubRegion nodes not read");
    }

    /// Overset blanking held in a structured zone's ZoneSubRegions: an "Iblank" array over
    /// vertices given by a PointRange or PointList overrides `iblank` there (all 1 before).
    void subregion_iblank(const cgsize_t* size, std::vector<std::int32_t>& iblank) {
        int nsub = 0, read = 0;
        f_.check(f_.cg.nsubregs(f_.fn(), B_, Z_, &nsub), where_);
        const std::size_t ni = static_cast<std::size_t>(size[0]), nj = static_cast<std::size_t>(size[1]),
                          nk = static_cast<std::size_t>(size[2]);
        for (int S = 1; S <= nsub; ++S) {
            char name[33] = {};
            int dimension = 0, bc_len = 0, gc_len = 0;
            CGNS_ENUMT(GridLocation_t) loc;
            CGNS_ENUMT(PointSetType_t) ptset;
            cgsize_t npnts = 0;
            f_.check(f_.cg.subreg_info(f_.fn(), B_, Z_, S, name, &dimension, &loc, &ptset, &npnts, &bc_len, &gc_len),
                     where_ + " ZoneSubRegion " + std::to_string(S));
            const std::string rw = where_ + " ZoneSubRegion '" + name + "'";
            if (loc != CGNS_ENUMV(Vertex) || bc_len || gc_len ||
                (ptset != CGNS_ENUMV(PointRange) && ptset != CGNS_ENUMV(PointList)))
                continue;
            std::vector<cgsize_t> pts(static_cast<std::size_t>(npnts) * 3);
            f_.check(f_.cg.subreg_ptset_read(f_.fn(), B_, Z_, S, pts.data()), rw + " points");
            std::vector<std::size_t> at;  // vertex index of each region value, in file order
            auto index = [&](cgsize_t i, cgsize_t j, cgsize_t k) {
                if (i < 1 || j < 1 || k < 1 || std::size_t(i) > ni || std::size_t(j) > nj || std::size_t(k) > nk)
                    f_.fail(rw, "point (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                                    ") is outside the zone");
                return std::size_t(i - 1) + ni * (std::size_t(j - 1) + nj * std::size_t(k - 1));
            };
            if (ptset == CGNS_ENUMV(PointRange)) {
                if (npnts != 2) f_.fail(rw, "a PointRange of " + std::to_string(npnts) + " points");
                for (cgsize_t k = pts[2]; k <= pts[5]; ++k)
                    for (cgsize_t j = pts[1]; j <= pts[4]; ++j)
                        for (cgsize_t i = pts[0]; i <= pts[3]; ++i) at.push_back(index(i, j, k));
            } else {
                for (std::size_t p = 0; p < static_cast<std::size_t>(npnts); ++p)
                    at.push_back(index(pts[3 * p], pts[3 * p + 1], pts[3 * p + 2]));
            }
            f_.check(f_.cg.go_to(f_.fn(), B_, "Zone_t", Z_, "ZoneSubRegion_t", S, "end"), rw);
            int narrays = 0;
            f_.check(f_.cg.narrays(&narrays), rw);
            for (int A = 1; A <= narrays; ++A) {
                char aname[33] = {};
                CGNS_ENUMT(DataType_t) type;
                int rank = 0;
                cgsize_t dims[12] = {};
                f_.check(f_.cg.array_info(A, aname, &type, &rank, dims), rw + " array " + std::to_string(A));
                std::string lower = aname;
                std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
                if (lower != "iblank") continue;
                std::size_t n = 1;
                for (int d = 0; d < rank && d < 12; ++d) n *= static_cast<std::size_t>(dims[d]);
                if (n != at.size())
                    f_.fail(rw, "array '" + std::string(aname) + "' has " + std::to_string(n) + " values for " +
                                    std::to_string(at.size()) + " points");
                std::vector<int> v(n);
                f_.check(f_.cg.array_read_as(A, CGNS_ENUMV(Integer), v.data()), rw + " array '" + aname + "'");
                if (iblank.empty()) iblank.assign(ni * nj * nk, 1);
                for (std::size_t q = 0; q < n; ++q) iblank[at[q]] = v[q];
                ++read;
                break;
            }
        }
        note_subregions(read);
    }

    /// The vertex field "iblank" of a structured zone, taken out of the fields.
    std::vector<std::int32_t> take_iblank(std::vector<detail::FileField>& fields) {
        std::vector<std::int32_t> iblank;
        for (auto it = fields.begin(); it != fields.end(); ++it) {
            if (it->name != "iblank" || it->on_cells || it->n_components != 1) continue;
            iblank.resize(it->values.size());
            for (std::size_t i = 0; i < iblank.size(); ++i) iblank[i] = static_cast<std::int32_t>(it->values[i]);
            fields.erase(it);
            break;
        }
        return iblank;
    }

    CellArrays elements(std::size_t n_vertices) {
        int nsections = 0;
        f_.check(f_.cg.nsections(f_.fn(), B_, Z_, &nsections), where_);
        std::vector<Section> sections;
        for (int S = 1; S <= nsections; ++S) {
            Section s;
            char sname[33] = {};
            CGNS_ENUMT(ElementType_t) type;
            int nbndry = 0, parent_flag = 0;
            f_.check(f_.cg.section_read(f_.fn(), B_, Z_, S, sname, &type, &s.start, &s.end, &nbndry, &parent_flag),
                     where_ + " section " + std::to_string(S));
            s.name = sname;
            const std::string sw = where_ + " section '" + s.name + "'";
            s.kind = element_kind(f_.cg, type);
            if (s.kind.kind == ElementKind::unknown)
                f_.fail(sw, std::string("element type ") + f_.cg.element_type_name(type) + " is not read by polyvol");
            if (s.end < s.start) f_.fail(sw, "element range " + std::to_string(s.start) + ".." + std::to_string(s.end));
            cgsize_t data_size = 0;
            f_.check(f_.cg.element_data_size(f_.fn(), B_, Z_, S, &data_size), sw);
            const std::size_t n = static_cast<std::size_t>(s.end - s.start + 1);
            if (s.kind.kind == ElementKind::volume || s.kind.kind == ElementKind::lower) {
                int npe = 0;
                f_.check(f_.cg.npe(type, &npe), sw);
                if (static_cast<std::size_t>(data_size) != n * static_cast<std::size_t>(npe))
                    f_.fail(sw, "holds " + std::to_string(data_size) + " vertex indices for " + std::to_string(n) + " " +
                                    f_.cg.element_type_name(type) + " elements of " + std::to_string(npe));
                if (s.kind.kind == ElementKind::lower) {
                    skipped_ += n;
                    continue;
                }
                s.index = S;  // read in chunks straight into the cells (below)
            } else {
                s.conn.resize(static_cast<std::size_t>(data_size));
                s.offsets.resize(n + 1);
                f_.check(f_.cg.poly_elements_read(f_.fn(), B_, Z_, S, s.conn.data(), s.offsets.data(), nullptr), sw);
                if (s.offsets[0] != 0 || s.offsets[n] != data_size)
                    f_.fail(sw, "element offsets do not span its " + std::to_string(data_size) + " values");
                for (std::size_t e = 0; e < n; ++e)
                    if (s.offsets[e + 1] < s.offsets[e]) f_.fail(sw, "element " + std::to_string(s.start + e) + ": offsets decrease");
            }
            sections.push_back(std::move(s));
        }
        std::sort(sections.begin(), sections.end(), [](const Section& a, const Section& b) { return a.start < b.start; });

        CellArrays cells;
        std::vector<Index> corners(8);
        auto vertex = [&](const Section& s, std::size_t e, cgsize_t v) -> Index {
            if (v < 1 || static_cast<std::size_t>(v) > n_vertices)
                f_.fail(where_ + " section '" + s.name + "'",
                        "element " + std::to_string(s.start + static_cast<cgsize_t>(e)) + ": vertex " + std::to_string(v) +
                            " is out of range 1.." + std::to_string(n_vertices));
            return static_cast<Index>(v - 1);
        };
        for (const Section& s : sections) {
            const std::size_t n = static_cast<std::size_t>(s.end - s.start + 1);
            if (s.kind.kind == ElementKind::volume) {
                const detail::FileCellType ft = s.kind.cell;
                const int nc = descriptor(ft.type).n_vertices;
                // Chunks of the section through a small buffer into the final array: a
                // million tetrahedra never hold their connectivity twice.
                std::vector<Index> values(n * static_cast<std::size_t>(nc));
                const std::size_t chunk = std::min<std::size_t>(n, 65536);
                std::vector<cgsize_t> buf(chunk * static_cast<std::size_t>(ft.n_nodes));
                std::array<Index, 8> file_corners{};
                for (std::size_t e0 = 0; e0 < n; e0 += chunk) {
                    const std::size_t m = std::min(chunk, n - e0);
                    const cgsize_t first = s.start + static_cast<cgsize_t>(e0);
                    f_.check(f_.cg.elements_partial_read(f_.fn(), B_, Z_, s.index, first, first + static_cast<cgsize_t>(m) - 1,
                                                      buf.data(), nullptr),
                             where_ + " section '" + s.name + "'");
                    for (std::size_t e = 0; e < m; ++e) {
                        const cgsize_t* p = buf.data() + e * static_cast<std::size_t>(ft.n_nodes);
                        for (int k = 0; k < nc; ++k) file_corners[k] = vertex(s, e0 + e, p[k]);
                        detail::to_vtk_order(detail::vtk_from_cgns, ft.type, file_corners.data(),
                                             values.data() + (e0 + e) * static_cast<std::size_t>(nc));
                    }
                }
                if (ft.quadratic) quadratic_ += n;
                cells.type.insert(cells.type.end(), n, ft.type);
                if (cells.vertices.empty()) cells.vertices = RaggedArray::uniform(static_cast<std::size_t>(nc), std::move(values));
                else cells.vertices.append_rows(static_cast<std::size_t>(nc), values);
            } else if (s.kind.kind == ElementKind::mixed) {
                for (std::size_t e = 0; e < n; ++e) {
                    const cgsize_t* p = s.conn.data() + s.offsets[e];
                    const std::size_t len = static_cast<std::size_t>(s.offsets[e + 1] - s.offsets[e]);
                    const auto type = static_cast<CGNS_ENUMT(ElementType_t)>(len ? p[0] : 0);
                    const ElementKind k = element_kind(f_.cg, type);
                    int npe = 0;
                    if (len == 0 || (k.kind != ElementKind::volume && k.kind != ElementKind::lower) ||
                        f_.cg.npe(type, &npe) != CG_OK || len != static_cast<std::size_t>(npe) + 1)
                        f_.fail(where_ + " section '" + s.name + "'",
                                "MIXED element " + std::to_string(s.start + static_cast<cgsize_t>(e)) +
                                    " has a bad type code or vertex count");
                    if (k.kind == ElementKind::lower) {
                        ++skipped_;
                        continue;
                    }
                    const int nc = descriptor(k.cell.type).n_vertices;
                    std::array<Index, 8> file_corners{};
                    for (int c = 0; c < nc; ++c) file_corners[c] = vertex(s, e, p[1 + c]);
                    detail::to_vtk_order(detail::vtk_from_cgns, k.cell.type, file_corners.data(), corners.data());
                    if (k.cell.quadratic) ++quadratic_;
                    cells.add(k.cell.type, std::span<const Index>(corners.data(), static_cast<std::size_t>(nc)));
                }
            } else if (s.kind.kind == ElementKind::nface) {
                add_polyhedra(s, sections, n_vertices, cells);
            } else if (s.kind.kind == ElementKind::ngon) {
                bool referenced = false;
                for (const Section& o : sections) referenced = referenced || o.kind.kind == ElementKind::nface;
                if (!referenced) skipped_ += n;  // faces only: a surface, or boundary faces
            }
        }
        return cells;
    }

    /// NFACE_n cells: signed element numbers of NGON_n faces (negative: the face's normal
    /// points into the cell, so its vertices are reversed to face out).
    void add_polyhedra(const Section& s, const std::vector<Section>& sections, std::size_t n_vertices, CellArrays& cells) {
        const std::string sw = where_ + " section '" + s.name + "'";
        std::vector<std::vector<Index>> faces;
        const std::size_t n = static_cast<std::size_t>(s.end - s.start + 1);
        for (std::size_t e = 0; e < n; ++e) {
            faces.clear();
            for (cgsize_t q = s.offsets[e]; q < s.offsets[e + 1]; ++q) {
                const cgsize_t ref = s.conn[static_cast<std::size_t>(q)];
                const cgsize_t id = ref < 0 ? -ref : ref;
                const Section* ngon = nullptr;
                for (const Section& o : sections)
                    if (o.kind.kind == ElementKind::ngon && id >= o.start && id <= o.end) ngon = &o;
                if (!ngon)
                    f_.fail(sw, "cell " + std::to_string(s.start + static_cast<cgsize_t>(e)) + ": face " + std::to_string(ref) +
                                    " is no NGON_n element");
                const std::size_t fi = static_cast<std::size_t>(id - ngon->start);
                std::vector<Index> fv;
                for (cgsize_t r = ngon->offsets[fi]; r < ngon->offsets[fi + 1]; ++r) {
                    const cgsize_t v = ngon->conn[static_cast<std::size_t>(r)];
                    if (v < 1 || static_cast<std::size_t>(v) > n_vertices)
                        f_.fail(where_ + " section '" + ngon->name + "'",
                                "face " + std::to_string(id) + ": vertex " + std::to_string(v) + " is out of range 1.." +
                                    std::to_string(n_vertices));
                    fv.push_back(static_cast<Index>(v - 1));
                }
                if (fv.size() < 3)
                    f_.fail(where_ + " section '" + ngon->name + "'", "face " + std::to_string(id) + " has fewer than 3 vertices");
                if (ref < 0) std::reverse(fv.begin(), fv.end());
                faces.push_back(std::move(fv));
            }
            if (faces.size() < 4)
                f_.fail(sw, "cell " + std::to_string(s.start + static_cast<cgsize_t>(e)) + " has fewer than 4 faces");
            cells.add_polyhedron(faces);
        }
    }

    const CgnsFile& f_;
    int B_, Z_;
    std::string where_;
    std::size_t skipped_ = 0, quadratic_ = 0;
};

}  // namespace

std::vector<MeshData> read_cgns_meshes(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw Error("cannot open: no such file", path);
    CgnsFile f(path, CG_MODE_READ, path);
    int nbases = 0;
    f.check(f.cg.nbases(f.fn(), &nbases), "the file");
    std::vector<MeshData> out;
    for (int B = 1; B <= nbases; ++B) {
        char base_name[33] = {};
        int cell_dim = 0, phys_dim = 0;
        f.check(f.cg.base_read(f.fn(), B, base_name, &cell_dim, &phys_dim), "base " + std::to_string(B));
        const std::string bw = std::string("base '") + base_name + "'";
        if (cell_dim != 3 || phys_dim != 3) {
            note(path, bw + ": cells of dimension " + std::to_string(cell_dim) + " in " + std::to_string(phys_dim) +
                           "-D space, not volumes; not read");
            continue;
        }
        int nzones = 0;
        f.check(f.cg.nzones(f.fn(), B, &nzones), bw);
        for (int Z = 1; Z <= nzones; ++Z) {
            char zone_name[33] = {};
            cgsize_t size[9] = {};
            f.check(f.cg.zone_read(f.fn(), B, Z, zone_name, size), bw + " zone " + std::to_string(Z));
            const std::string zw = bw + " zone '" + zone_name + "'";
            CGNS_ENUMT(ZoneType_t) type;
            f.check(f.cg.zone_type(f.fn(), B, Z, &type), zw);
            if (type != CGNS_ENUMV(Structured) && type != CGNS_ENUMV(Unstructured)) f.fail(zw, "zone type is neither Structured nor Unstructured");
            int nholes = 0;
            f.check(f.cg.nholes(f.fn(), B, Z, &nholes), zw);
            if (nholes)
                note(path, zw + ": " + std::to_string(nholes) + " OversetHoles not read (blanking comes from an Iblank field only)");
            const std::string name = nbases > 1 ? std::string(base_name) + "/" + zone_name : std::string(zone_name);
            ZoneReader z(f, B, Z, zw);
            out.push_back(z.read(name, type == CGNS_ENUMV(Structured), size));
        }
    }
    if (out.empty()) throw Error("no 3D zone to read", path);
    return out;
}

// ---------------------------------------------------------------------------------------
// Writing

namespace {

/// CGNS names hold at most 32 characters and no '/'.
std::string cgns_name(std::string name) {
    std::replace(name.begin(), name.end(), '/', '_');
    if (name.size() > 32) name.resize(32);
    if (name.empty()) name = "Zone";
    return name;
}

class ZoneWriter {
public:
    ZoneWriter(const CgnsFile& f, int B, const std::string& path) : f_(f), B_(B), path_(path) {}

    void write(const MeshView& g, const std::string& zone_name, std::span<const std::string> selected) {
        const std::string zw = "zone '" + zone_name + "'";
        const auto* iblank = g.vertex_properties.find<std::int32_t>("iblank");
        const auto [ni, nj, nk] = g.dims;
        bool structured = g.is_complete_block();
        if (!structured && g.kind == GridKind::curvilinear && iblank && ni >= 2 && nj >= 2 && nk >= 2 &&
            g.positions.size() == std::size_t(ni) * nj * nk)
            structured = detail::unblanked_cells(g.dims, *iblank).size() == g.n_cells();
        // A vector as its SIDS X, Y, Z fields, a tensor as XX .. ZZ (9, or 6 when symmetric).
        constexpr int scalars_vectors_tensors[] = {1, 3, 6, 9};
        std::vector<detail::OutField> fields = detail::out_fields(g, selected, path_, scalars_vectors_tensors);
        int Z = 0;
        if (structured) {
            const auto n = [](Index d) { return static_cast<cgsize_t>(d); };
            const cgsize_t size[9] = {n(ni), n(nj), n(nk), n(ni) - 1, n(nj) - 1, n(nk) - 1, 0, 0, 0};
            f_.check(f_.cg.zone_write(f_.fn(), B_, zone_name.c_str(), size, CGNS_ENUMV(Structured), &Z), zw);
        } else {
            const cgsize_t size[3] = {static_cast<cgsize_t>(g.positions.size()), static_cast<cgsize_t>(g.n_cells()), 0};
            f_.check(f_.cg.zone_write(f_.fn(), B_, zone_name.c_str(), size, CGNS_ENUMV(Unstructured), &Z), zw);
        }
        coordinates(g, Z, zw);
        std::vector<std::size_t> cell_order;  // file cell -> grid cell; empty: the same
        if (structured) {
            if (g.n_cells() != std::size_t(ni - 1) * (nj - 1) * (nk - 1)) cell_order = detail::unblanked_cells(g.dims, *iblank);
        } else {
            cell_order = sections(g, Z, zw);
        }
        const std::size_t n_file_cells = structured ? std::size_t(ni - 1) * (nj - 1) * (nk - 1) : g.n_cells();
        solution(fields, false, Z, zw, g.positions.size(), {}, structured);
        solution(fields, true, Z, zw, n_file_cells, cell_order, structured);
    }

private:
    void coordinates(const MeshView& g, int Z, const std::string& zw) {
        static constexpr const char* names[] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
        std::vector<double> c(g.positions.size());
        for (int k = 0; k < 3; ++k) {
            for (std::size_t i = 0; i < c.size(); ++i) c[i] = g.positions[i][k];
            int C = 0;
            f_.check(f_.cg.coord_write(f_.fn(), B_, Z, CGNS_ENUMV(RealDouble), names[k], c.data(), &C), zw + " " + names[k]);
        }
    }

    /// One section of the one type, or MIXED, for the cells that are not polyhedra; then
    /// NGON_n (each face once) and NFACE_n for the polyhedra. Returns the file's cell order
    /// (grid cell of each file cell) when it differs from the grid's.
    std::vector<std::size_t> sections(const MeshView& g, int Z, const std::string& zw) {
        const CellArrays& cells = g.cells;
        const std::size_t n = cells.size();
        std::vector<std::size_t> order;
        order.reserve(n);
        std::array<std::size_t, 5> per_type{};
        for (std::size_t c = 0; c < n; ++c) ++per_type[static_cast<int>(cells.type[c])];
        const std::size_t n_poly = per_type[static_cast<int>(CellType::polyhedron)];
        const std::size_t n_std = n - n_poly;
        int n_types = 0;
        CellType only = CellType::tetrahedron;
        for (int t = 0; t < 4; ++t)
            if (per_type[t]) ++n_types, only = static_cast<CellType>(t);
        cgsize_t next = 1;
        if (n_std) {
            std::vector<cgsize_t> conn;
            std::vector<cgsize_t> offsets;
            conn.reserve(cells.vertices.values().size() + (n_types > 1 ? n_std : 0));
            if (n_types > 1) offsets.reserve(n_std + 1), offsets.push_back(0);
            std::array<cgsize_t, 8> file_corners{};
            for (std::size_t c = 0; c < n; ++c) {
                const CellType t = cells.type[c];
                if (static_cast<int>(t) >= 4) continue;  // polyhedra (the comparison GCC's bounds check sees)
                order.push_back(c);
                const auto v = cells.vertices[c];
                if (n_types > 1) conn.push_back(cgns_type(t));
                detail::from_vtk_order(detail::vtk_from_cgns, t, v.data(), file_corners.data());
                for (std::size_t k = 0; k < v.size(); ++k) conn.push_back(file_corners[k] + 1);
                if (n_types > 1) offsets.push_back(static_cast<cgsize_t>(conn.size()));
            }
            const cgsize_t end = next + static_cast<cgsize_t>(n_std) - 1;
            int S = 0;
            if (n_types > 1)
                f_.check(f_.cg.poly_section_write(f_.fn(), B_, Z, "Elements", CGNS_ENUMV(MIXED), next, end, 0, conn.data(),
                                               offsets.data(), &S),
                         zw + " section 'Elements'");
            else
                f_.check(f_.cg.section_write(f_.fn(), B_, Z, "Elements", cgns_type(only), next, end, 0, conn.data(), &S),
                         zw + " section 'Elements'");
            next = end + 1;
        }
        if (n_poly) polyhedra(g, Z, zw, next, order);
        bool same = true;  // polyhedra after the others keep the order when they come last
        for (std::size_t i = 0; i < order.size() && same; ++i) same = order[i] == i;
        if (same) order.clear();
        return order;
    }

    void polyhedra(const MeshView& g, int Z, const std::string& zw, cgsize_t first, std::vector<std::size_t>& order) {
        const CellArrays& cells = g.cells;
        // Faces by their sorted vertex keys: each face is written once, and the second cell that
        // has it refers to it negated (its vertices run the other way round for that cell).
        std::map<std::vector<Index>, cgsize_t> face_ids;
        std::vector<cgsize_t> face_conn, face_offsets{0};
        std::vector<cgsize_t> cell_conn, cell_offsets{0};
        std::size_t poly = 0, row = 0;
        std::vector<std::size_t> poly_first_row;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (cells.type[c] != CellType::polyhedron) continue;
            poly_first_row.push_back(row);
            row += cells.polyhedron_face_count[poly++];
        }
        // Face element numbers start after the non-polyhedra; cell numbers after the faces.
        poly = 0;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (cells.type[c] != CellType::polyhedron) continue;
            order.push_back(c);
            const Index nf = cells.polyhedron_face_count[poly];
            for (Index k = 0; k < nf; ++k) {
                const auto fv = cells.polyhedron_faces[poly_first_row[poly] + k];
                std::vector<Index> key(fv.begin(), fv.end());
                std::sort(key.begin(), key.end());
                auto [it, fresh] = face_ids.try_emplace(std::move(key), 0);
                if (fresh) {
                    it->second = static_cast<cgsize_t>(face_offsets.size());  // 1-based among faces
                    for (Index v : fv) face_conn.push_back(static_cast<cgsize_t>(v) + 1);
                    face_offsets.push_back(static_cast<cgsize_t>(face_conn.size()));
                    cell_conn.push_back(first - 1 + it->second);
                } else {
                    cell_conn.push_back(-(first - 1 + it->second));
                }
            }
            cell_offsets.push_back(static_cast<cgsize_t>(cell_conn.size()));
            ++poly;
        }
        const cgsize_t n_faces = static_cast<cgsize_t>(face_offsets.size() - 1);
        const cgsize_t n_cells = static_cast<cgsize_t>(cell_offsets.size() - 1);
        int S = 0;
        f_.check(f_.cg.poly_section_write(f_.fn(), B_, Z, "Faces", CGNS_ENUMV(NGON_n), first, first + n_faces - 1, 0,
                                       face_conn.data(), face_offsets.data(), &S),
                 zw + " section 'Faces'");
        f_.check(f_.cg.poly_section_write(f_.fn(), B_, Z, "Polyhedra", CGNS_ENUMV(NFACE_n), first + n_faces,
                                       first + n_faces + n_cells - 1, 0, cell_conn.data(), cell_offsets.data(), &S),
                 zw + " section 'Polyhedra'");
    }

    void solution(const std::vector<detail::OutField>& fields, bool on_cells, int Z, const std::string& zw, std::size_t n,
                  std::span<const std::size_t> order, bool structured) {
        const bool any = std::any_of(fields.begin(), fields.end(), [&](const detail::OutField& f) { return f.on_cells == on_cells; });
        if (!any) return;
        const char* sol_name = on_cells ? "FlowSolutionCell" : "FlowSolution";
        const std::string sw = zw + " FlowSolution '" + sol_name + "'";
        int S = 0;
        f_.check(f_.cg.sol_write(f_.fn(), B_, Z, sol_name, on_cells ? CGNS_ENUMV(CellCenter) : CGNS_ENUMV(Vertex), &S), sw);
        // A blanked block's cells: `order` lists the kept ones among the block's; the others
        // get NaN. An unstructured zone's: `order` is the file's order of the grid's cells.
        const bool scatter = structured && !order.empty();
        std::vector<double> values(n);
        std::vector<int> ints(n);
        for (const detail::OutField& f : fields) {
            if (f.on_cells != on_cells) continue;
            const std::string sids = to_sids(f.name);
            for (int k = 0; k < f.n_components; ++k) {
                const std::string name = cgns_name(sids + std::string(component_suffix(f.n_components, k)));
                int F = 0;
                if (f.integers && !scatter) {
                    for (std::size_t i = 0; i < n; ++i) ints[i] = f.integers[order.empty() ? i : order[i]];
                    f_.check(f_.cg.field_write(f_.fn(), B_, Z, S, CGNS_ENUMV(Integer), name.c_str(), ints.data(), &F),
                             sw + " field '" + name + "'");
                    continue;
                }
                if (scatter) {
                    std::fill(values.begin(), values.end(), std::numeric_limits<double>::quiet_NaN());
                    for (std::size_t i = 0; i < order.size(); ++i) values[order[i]] = f.component(i, k);
                } else {
                    for (std::size_t i = 0; i < n; ++i) values[i] = f.component(order.empty() ? i : order[i], k);
                }
                f_.check(f_.cg.field_write(f_.fn(), B_, Z, S, CGNS_ENUMV(RealDouble), name.c_str(), values.data(), &F),
                         sw + " field '" + name + "'");
            }
        }
    }

    const CgnsFile& f_;
    int B_;
    const std::string& path_;
};

}  // namespace

void write_cgns(std::span<const MeshView> meshes, const std::string& path, const WriteOptions& options) {
    if (options.encoding == Encoding::ascii) throw Error("CGNS files are binary (HDF5); ASCII is not available", path);
    if (meshes.empty()) throw Error("no grid to write", path);
    std::random_device rd;
    const std::string tmp = path + ".tmp-" + std::to_string(rd() % 1000000);
    try {
        const CgnsApi& cg = cgns_api(path);
        if (cg.set_file_type(CG_FILE_HDF5) != CG_OK) throw Error(std::string("CGNS: ") + cg.get_error(), path);
        CgnsFile f(tmp, CG_MODE_WRITE, path);
        int B = 0;
        f.check(f.cg.base_write(f.fn(), "Base", 3, 3, &B), "base 'Base'");
        // polyvol does not know the units: say so (cgnscheck warns on every array otherwise).
        f.check(f.cg.go_to(f.fn(), B, "end"), "base 'Base'");
        f.check(f.cg.dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "base 'Base' DataClass");
        std::vector<std::string> names;
        for (const MeshView& g : meshes) {
            std::string name = cgns_name(g.name);
            for (int k = 2; std::find(names.begin(), names.end(), name) != names.end(); ++k) {
                const std::string suffix = "_" + std::to_string(k);
                name = cgns_name(g.name);
                name.resize(std::min(name.size(), 32 - suffix.size()));
                name += suffix;
            }
            names.push_back(name);
            ZoneWriter(f, B, path).write(g, name, options.fields);
        }
        f.close_checked();
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw Error("cannot rename the written file into place: " + ec.message(), path);
    }
}

}  // namespace polyvol
