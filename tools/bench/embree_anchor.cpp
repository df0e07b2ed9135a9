#include "embree_anchor.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gridshadow::bench {
namespace {

struct Context {
    RTCIntersectContext base;  // first, so Embree's pointer is ours
    int exclude_prim;
};

// Skips the ray's own triangle, like the shader's exclusion by id.
void skip_own(const RTCFilterFunctionNArguments* args) {
    const auto* ctx = reinterpret_cast<const Context*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        if (static_cast<int>(RTCHitN_primID(args->hit, args->N, i)) == ctx->exclude_prim) args->valid[i] = 0;
    }
}

}  // namespace

EmbreeResult embree_trace(const SceneGeometry& scene, const std::vector<ShadowRay>& rays, int repeat) {
    EmbreeResult r;
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("Embree: rtcNewDevice failed");
    std::vector<int> prim_of(scene.triangles.size(), -1);
    std::vector<float> vertices;
    std::vector<unsigned> indices;
    for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
        if (!scene.caster[i]) continue;
        prim_of[i] = static_cast<int>(indices.size() / 3);
        for (const glm::vec3& v : scene.triangles[i]) {
            indices.push_back(static_cast<unsigned>(vertices.size() / 3));
            vertices.insert(vertices.end(), {v.x, v.y, v.z});
        }
    }
    const auto t0 = std::chrono::steady_clock::now();
    RTCScene rs = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), vertices.size() / 3 + 1));
    std::copy(vertices.begin(), vertices.end(), vb);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), indices.size() / 3));
    std::copy(indices.begin(), indices.end(), ib);
    rtcSetGeometryOccludedFilterFunction(geom, skip_own);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(rs, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(rs);
    r.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.blocked.assign(rays.size(), 0);
    r.trace_seconds = 1e30;
    for (int k = 0; k < repeat; ++k) {
        const auto a = std::chrono::steady_clock::now();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
            Context ctx;
            rtcInitIntersectContext(&ctx.base);
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
                const ShadowRay& s = rays[i];
                ctx.exclude_prim = s.exclude >= 0 ? prim_of[static_cast<std::size_t>(s.exclude)] : -1;
                RTCRay ray{};
                ray.org_x = s.origin.x;
                ray.org_y = s.origin.y;
                ray.org_z = s.origin.z;
                ray.dir_x = s.dir.x;
                ray.dir_y = s.dir.y;
                ray.dir_z = s.dir.z;
                ray.tnear = 0.0f;
                ray.tfar = s.t_max;
                ray.mask = 0xFFFFFFFFu;
                rtcOccluded1(rs, &ctx.base, &ray);
                r.blocked[i] = ray.tfar < 0.0f ? 1 : 0;
            }
        });
        r.trace_seconds = std::min(r.trace_seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
    rtcReleaseScene(rs);
    rtcReleaseDevice(device);
    return r;
}

}  // namespace gridshadow::bench
