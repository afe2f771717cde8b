// SPDX-License-Identifier: MIT
#pragma once
/// Named, typed arrays for one kind of entity (vertices, faces or cells), in the manner of
/// OpenVolumeMesh's resource manager: a missing or mistyped property is std::nullopt from
/// find() or a polyvol::Error from get(), never a silent default.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

using PropertyArray =
    std::variant<std::vector<double>, std::vector<glm::dvec3>, std::vector<std::int32_t>>;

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

}  // namespace polyvol
