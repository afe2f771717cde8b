// SPDX-License-Identifier: MIT
#pragma once
/// Rows of indices of varying length in one flat array (CSR). When every row has the
/// same length the offsets are not stored, which saves 4 bytes a row on pure tetrahedral
/// or pure hexahedral meshes.
#include <cstddef>
#include <span>
#include <vector>

#include "polyvol/mesh/handles.hpp"

namespace polyvol {

class RaggedArray {
public:
    std::size_t size() const { return n_rows_; }
    bool empty() const { return n_rows_ == 0; }

    std::span<const Index> operator[](std::size_t row) const {
        if (offsets_.empty()) return {values_.data() + row * stride_, stride_};
        return {values_.data() + offsets_[row], offsets_[row + 1] - offsets_[row]};
    }
    std::span<Index> row(std::size_t row) {
        if (offsets_.empty()) return {values_.data() + row * stride_, stride_};
        return {values_.data() + offsets_[row], offsets_[row + 1] - offsets_[row]};
    }
    /// First value of `row` in values().
    std::size_t row_begin(std::size_t row) const {
        return offsets_.empty() ? row * stride_ : offsets_[row];
    }
    std::size_t row_size(std::size_t row) const {
        return offsets_.empty() ? stride_ : offsets_[row + 1] - offsets_[row];
    }

    void push_back(std::span<const Index> row) {
        if (n_rows_ == 0 && offsets_.empty()) stride_ = row.size();
        if (offsets_.empty() && row.size() != stride_) {
            offsets_.resize(n_rows_ + 1);
            for (std::size_t r = 0; r <= n_rows_; ++r) offsets_[r] = static_cast<Index>(r * stride_);
        }
        values_.insert(values_.end(), row.begin(), row.end());
        if (!offsets_.empty()) offsets_.push_back(static_cast<Index>(values_.size()));
        ++n_rows_;
    }

    /// Rows of `stride` values each, given one after the other: push_back of each, in one go.
    void append_rows(std::size_t stride, std::span<const Index> rows) {
        if (stride == 0 || rows.empty()) return;
        if (n_rows_ == 0 && offsets_.empty()) stride_ = stride;
        if (offsets_.empty() && stride != stride_) {
            offsets_.resize(n_rows_ + 1);
            for (std::size_t r = 0; r <= n_rows_; ++r) offsets_[r] = static_cast<Index>(r * stride_);
        }
        const std::size_t n = rows.size() / stride;
        values_.insert(values_.end(), rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(n * stride));
        if (!offsets_.empty())
            for (std::size_t r = 0; r < n; ++r) offsets_.push_back(offsets_.back() + static_cast<Index>(stride));
        n_rows_ += n;
    }

    /// Rows of one fixed length, values given whole (n_rows * stride).
    static RaggedArray uniform(std::size_t stride, std::vector<Index> values) {
        RaggedArray a;
        a.stride_ = stride;
        a.n_rows_ = stride == 0 ? 0 : values.size() / stride;
        a.values_ = std::move(values);
        return a;
    }
    /// Rows given by offsets (n_rows + 1, starting at 0) into values.
    static RaggedArray from_offsets(std::vector<Index> offsets, std::vector<Index> values) {
        RaggedArray a;
        a.n_rows_ = offsets.empty() ? 0 : offsets.size() - 1;
        a.offsets_ = std::move(offsets);
        a.values_ = std::move(values);
        return a;
    }

    const std::vector<Index>& values() const { return values_; }
    std::vector<Index>& values() { return values_; }
    bool is_uniform() const { return offsets_.empty(); }
    std::size_t bytes() const {
        return offsets_.capacity() * sizeof(Index) + values_.capacity() * sizeof(Index);
    }

private:
    std::vector<Index> offsets_;
    std::vector<Index> values_;
    std::size_t stride_ = 0;
    std::size_t n_rows_ = 0;
};

}  // namespace polyvol
