// SPDX-License-Identifier: MIT
#include "polyvol/mesh/properties.hpp"

namespace polyvol {

void PropertySet::set_n_entities(std::size_t n) {
    if (!properties_.empty() && n != n_entities_)
        throw Error("cannot resize " + entity_ + " properties from " + std::to_string(n_entities_) +
                    " to " + std::to_string(n));
    n_entities_ = n;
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
        std::visit([&](const auto& v) { b += v.capacity() * sizeof(v[0]); }, array);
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
