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

struct EmbreeAnchor::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<int> prim_of;  // scene triangle id -> Embree primitive id (-1: not a caster)
    double build_s = 0.0, last_s = 0.0;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

EmbreeAnchor::EmbreeAnchor(const SceneGeometry& g) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.device = rtcNewDevice(nullptr);
    if (!m.device) throw std::runtime_error("Embree: rtcNewDevice failed");
    m.prim_of.assign(g.triangles.size(), -1);
    std::vector<float> vertices;
    std::vector<unsigned> indices;
    for (std::size_t i = 0; i < g.triangles.size(); ++i) {
        if (!g.caster[i]) continue;
        m.prim_of[i] = static_cast<int>(indices.size() / 3);
        for (const glm::vec3& v : g.triangles[i]) {
            indices.push_back(static_cast<unsigned>(vertices.size() / 3));
            vertices.insert(vertices.end(), {v.x, v.y, v.z});
        }
    }
    const auto t0 = std::chrono::steady_clock::now();
    m.scene = rtcNewScene(m.device);
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // One spare vertex: Embree may read 16 bytes from the last 12-byte vertex.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), vertices.size() / 3 + 1));
    std::copy(vertices.begin(), vertices.end(), vb);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), indices.size() / 3));
    std::copy(indices.begin(), indices.end(), ib);
    rtcSetGeometryOccludedFilterFunction(geom, skip_own);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(m.scene);
    m.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeAnchor::~EmbreeAnchor() = default;

double EmbreeAnchor::build_seconds() const { return impl_->build_s; }

double EmbreeAnchor::last_seconds() const { return impl_->last_s; }

std::vector<uint8_t> EmbreeAnchor::trace(const std::vector<ShadowRay>& rays) {
    Impl& m = *impl_;
    std::vector<uint8_t> blocked(rays.size(), 0);
    const auto a = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
        Context ctx;
        rtcInitIntersectContext(&ctx.base);
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const ShadowRay& s = rays[i];
            ctx.exclude_prim = s.exclude >= 0 ? m.prim_of[static_cast<std::size_t>(s.exclude)] : -1;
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
            rtcOccluded1(m.scene, &ctx.base, &ray);
            blocked[i] = ray.tfar < 0.0f ? 1 : 0;
        }
    });
    m.last_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    return blocked;
}

}  // namespace gridshadow::bench
