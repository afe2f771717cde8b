// SPDX-License-Identifier: MIT
#include "polyvol/mesh/properties.hpp"

namespace polyvol {

void PropertySet::set_n_entities(std::size_t n) {
    if (!properties_.empty() && n != n_entities_)
        throw Error("cannot resize " + entity_ + " properties from " + std::to_string(n_entities_) +
                    " to " + std::to_string(n));
    n_entities_ = n;
}

TupleArray& PropertySet::add_tuples(const std::string& name, TupleArray values) {
    if (values.n_components < 1 || values.values.size() != n_entities_ * std::size_t(values.n_components))
        throw Error(entity_ + " property '" + name + "' has " + std::to_string(values.values.size()) + " values for " +
                    std::to_string(n_entities_) + " " + entities_ + " of " + std::to_string(values.n_components) +
                    " components");
    auto& slot = properties_[name];
    slot = std::move(values);
    return std::get<TupleArray>(slot);
}

void PropertySet::add_array(const std::string& name, PropertyArray values) {
    std::visit(
        [&]<class A>(A& v) {
            if constexpr (std::is_same_v<A, TupleArray>) add_tuples(name, std::move(v));
            else add(name, std::move(v));
        },
        values);
}

void PropertySet::remove(std::string_view name) {
    auto it = properties_.find(name);
    if (it != properties_.end()) properties_.erase(it);
}

std::vector<std::string> PropertySet::names() const {
    std::vector<std::string> out;
    for (const auto& [name, _] : properties_) out.push_back(name);
    return out;
}

std::size_t PropertySet::bytes() const {
    std::size_t b = 0;
    for (const auto& [name, array] : properties_)
        std::visit(
            [&]<class A>(const A& v) {
                if constexpr (std::is_same_v<A, TupleArray>) b += v.values.capacity() * sizeof(double);
                else b += v.capacity() * sizeof(v[0]);
            },
            array);
    return b;
}

Error PropertySet::missing(std::string_view name, bool wrong_type) const {
    if (wrong_type)
        return Error(entity_ + " property '" + std::string(name) + "' has another type than asked for");
    std::string have;
    for (const auto& [n, _] : properties_) have += (have.empty() ? "" : ", ") + n;
    return Error("no " + entity_ + " property '" + std::string(name) + "'" +
                 (have.empty() ? std::string(" (there are none)") : " (there are: " + have + ")"));
}

}  // namespace polyvol
