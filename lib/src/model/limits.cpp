#include "arm/model/limits.hpp"

namespace arm {

std::optional<int> first_joint_outside_limits(const Model& model, const JointVector& q,
                                              double tolerance) {
    const int n = joint_count(model);
    for (int i = 0; i < n; ++i) {
        // A value missing (q shorter than the model) is no value inside the limits.
        if (i >= q.size()) return i;
        const Joint& j = model.joints[static_cast<size_t>(i)];
        if (!(q[i] >= j.min - tolerance && q[i] <= j.max + tolerance)) return i;
    }
    return std::nullopt;
}

}  // namespace arm
