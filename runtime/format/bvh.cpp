#include "bvh.hpp"

namespace gridshadow {

Bounds bvh_child_box(const BvhNode& n, int k) {
    return {glm::vec3(n.x[2 * k], n.y[2 * k], n.z[2 * k]), glm::vec3(n.x[2 * k + 1], n.y[2 * k + 1], n.z[2 * k + 1])};
}

}  // namespace gridshadow
