// SPDX-License-Identifier: MIT
#pragma once
/// Typed handles in the style of OpenVolumeMesh: one 32-bit index, -1 is invalid.
/// Half-faces are implicit: the sides of face f are 2f and 2f+1.
#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>

namespace polyvol {

using Index = std::uint32_t;
inline constexpr Index invalid_index = 0xffffffffu;

template <class Tag>
class Handle {
public:
    constexpr Handle() = default;
    constexpr explicit Handle(Index idx) : idx_(idx) {}
    constexpr Index idx() const { return idx_; }
    constexpr bool is_valid() const { return idx_ != invalid_index; }
    constexpr auto operator<=>(const Handle&) const = default;

private:
    Index idx_ = invalid_index;
};

struct VertexTag {};
struct FaceTag {};
struct HalfFaceTag {};
struct CellTag {};

using VertexHandle = Handle<VertexTag>;
using FaceHandle = Handle<FaceTag>;
using HalfFaceHandle = Handle<HalfFaceTag>;
using CellHandle = Handle<CellTag>;

constexpr HalfFaceHandle halfface(FaceHandle f, unsigned side) {
    return HalfFaceHandle(2 * f.idx() + side);
}
constexpr HalfFaceHandle opposite(HalfFaceHandle h) { return HalfFaceHandle(h.idx() ^ 1u); }
constexpr FaceHandle face(HalfFaceHandle h) { return FaceHandle(h.idx() >> 1); }

}  // namespace polyvol

template <class Tag>
struct std::hash<polyvol::Handle<Tag>> {
    std::size_t operator()(polyvol::Handle<Tag> h) const noexcept {
        return std::hash<polyvol::Index>{}(h.idx());
    }
};
