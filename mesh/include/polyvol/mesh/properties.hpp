// SPDX-License-Identifier: MIT
#pragma once
/// Named, typed arrays for one kind of entity (vertices, faces or cells), in the manner of
/// OpenVolumeMesh's resource manager: a missing or mistyped property is std::nullopt from
/// find() or a polyvol::Error from get(), never a silent default.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

/// An array of n_components values per entity for the shapes that are neither a scalar nor
/// a 3-vector: 2D vectors (2), symmetric tensors (6), full tensors (9), any count a file
/// holds. Kept whole, not as one property per component, so a writer gives it back with its
/// shape. values: n_entities x n_components, row-major (one entity's components together).
struct TupleArray {
    int n_components = 2;
    std::vector<double> values;
    /// Every value an int32 from an integer array of the file (written back as Int32).
    bool integer = false;

    std::size_t size() const { return n_components > 0 ? values.size() / std::size_t(n_components) : 0; }
    bool operator==(const TupleArray&) const = default;
};

using PropertyArray =
    std::variant<std::vector<double>, std::vector<glm::dvec3>, std::vector<std::int32_t>, TupleArray>;

/// One array about the whole data set rather than its entities (VTK's FieldData beyond a
/// single number, which Grid::attributes holds): a time series, a QA or info record, a
/// title. n_tuples x n_components numbers, or as many strings.
struct DatasetArray {
    std::string name;
    int n_components = 1;
    bool integer = false;              ///< numbers from an integer array of the file
    bool is_string = false;            ///< strings (values empty) rather than numbers
    std::vector<double> values;        ///< n_tuples x n_components, row-major
    std::vector<std::string> strings;  ///< n_tuples x n_components, for a string array

    std::size_t n_tuples() const {
        const std::size_t n = is_string ? strings.size() : values.size();
        return n_components > 0 ? n / std::size_t(n_components) : 0;
    }
    bool operator==(const DatasetArray&) const = default;
};

template <class T>
inline constexpr bool is_property_type =
    std::is_same_v<T, double> || std::is_same_v<T, glm::dvec3> || std::is_same_v<T, std::int32_t>;

class PropertySet {
public:
    PropertySet() = default;
    /// entity: "vertex", "face" or "cell"; entities: its plural, for messages.
    PropertySet(std::string entity, std::string entities)
        : entity_(std::move(entity)), entities_(std::move(entities)) {}

    /// Number of entities every property has (vertices, faces or cells).
    std::size_t n_entities() const { return n_entities_; }
    void set_n_entities(std::size_t n);

    /// Adds (or replaces) a property; `values` must have n_entities() entries.
    template <class T>
    std::vector<T>& add(const std::string& name, std::vector<T> values) {
        static_assert(is_property_type<T>);
        if (values.size() != n_entities_)
            throw Error(entity_ + " property '" + name + "' has " + std::to_string(values.size()) +
                        " values for " + std::to_string(n_entities_) + " " + entities_);
        auto& slot = properties_[name];
        slot = std::move(values);
        return std::get<std::vector<T>>(slot);
    }

    /// Adds (or replaces) an array of several components per entity; values must hold
    /// n_entities() x n_components.
    TupleArray& add_tuples(const std::string& name, TupleArray values);

    /// Adds (or replaces) a property of any of the types, checked as add and add_tuples do.
    void add_array(const std::string& name, PropertyArray values);

    const TupleArray* find_tuples(std::string_view name) const {
        auto it = properties_.find(name);
        return it == properties_.end() ? nullptr : std::get_if<TupleArray>(&it->second);
    }

    template <class T>
    const std::vector<T>* find(std::string_view name) const {
        auto it = properties_.find(name);
        if (it == properties_.end()) return nullptr;
        return std::get_if<std::vector<T>>(&it->second);
    }
    template <class T>
    std::vector<T>* find(std::string_view name) {
        auto it = properties_.find(name);
        if (it == properties_.end()) return nullptr;
        return std::get_if<std::vector<T>>(&it->second);
    }

    /// Throws polyvol::Error naming the properties there are when `name` is missing.
    template <class T>
    const std::vector<T>& get(std::string_view name) const {
        if (auto* p = find<T>(name)) return *p;
        throw missing(name, contains(name));
    }

    bool contains(std::string_view name) const { return properties_.find(name) != properties_.end(); }
    void remove(std::string_view name);
    std::vector<std::string> names() const;
    const std::map<std::string, PropertyArray, std::less<>>& all() const { return properties_; }
    std::size_t bytes() const;

private:
    Error missing(std::string_view name, bool wrong_type) const;

    std::string entity_ = "entity";
    std::string entities_ = "entities";
    std::size_t n_entities_ = 0;
    std::map<std::string, PropertyArray, std::less<>> properties_;
};

/// A field read as one scalar per entity (see scalar_field): a view of the property itself
/// when it is one (no copy), or of the magnitudes or components computed into `derived`
/// (a vector keeps its buffer when moved, so the view survives a move).
struct ScalarField {
    enum class From { scalar, magnitude, component };
    std::span<const double> values;
    std::vector<double> derived;
    From from = From::scalar;
};

/// One scalar per entity for a field name, by the rule every command follows (README,
/// "Vector fields"): the array of that exact name when it holds real scalars, or vectors
/// (by their length); otherwise "NAME_x", "NAME_y", "NAME_z" is a component of the vector
/// NAME, and "NAME_K" (K from 0) component K of the array NAME of several components (a
/// tensor). Null when the set has no such field; integer arrays are labels, not fields.
std::optional<ScalarField> scalar_field(const PropertySet& set, std::string_view name);

}  // namespace polyvol
