// SPDX-License-Identifier: MIT
#include "polyvol/mesh/properties.hpp"

#include <glm/geometric.hpp>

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

std::optional<ScalarField> scalar_field(const PropertySet& set, std::string_view name) {
    if (const auto* s = set.find<double>(name)) return ScalarField{*s, {}, ScalarField::From::scalar};
    // The one computed case left: values[i] = value(i) over n entities.
    const auto computed = [](std::size_t n, ScalarField::From from, auto&& value) {
        ScalarField f{{}, std::vector<double>(n), from};
        for (std::size_t i = 0; i < n; ++i) f.derived[i] = value(i);
        f.values = f.derived;
        return f;
    };
    if (const auto* v = set.find<glm::dvec3>(name))
        return computed(v->size(), ScalarField::From::magnitude, [v](std::size_t i) { return glm::length((*v)[i]); });
    if (set.contains(name)) return std::nullopt;  // labels and tensors by their own name
    const std::size_t cut = name.rfind('_');
    if (cut == std::string_view::npos || cut == 0 || cut + 1 == name.size()) return std::nullopt;
    const std::string_view base = name.substr(0, cut), suffix = name.substr(cut + 1);
    if (const auto* v = set.find<glm::dvec3>(base); v && suffix.size() == 1 && suffix[0] >= 'x' && suffix[0] <= 'z') {
        const int k = suffix[0] - 'x';
        return computed(v->size(), ScalarField::From::component, [v, k](std::size_t i) { return (*v)[i][k]; });
    }
    const TupleArray* t = set.find_tuples(base);
    if (!t || suffix.size() > 3 || suffix.find_first_not_of("0123456789") != std::string_view::npos ||
        (suffix.size() > 1 && suffix[0] == '0'))
        return std::nullopt;
    const int k = std::stoi(std::string(suffix));
    if (k >= t->n_components) return std::nullopt;
    const auto stride = std::size_t(t->n_components);
    return computed(t->size(), ScalarField::From::component,
                    [t, k, stride](std::size_t i) { return t->values[i * stride + std::size_t(k)]; });
}

}  // namespace polyvol
