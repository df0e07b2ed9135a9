#include "embree_anchor.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <string>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

namespace gridshadow::bench {

namespace {

// No primitive: the id of a ray that excludes nothing.
constexpr unsigned kNoPrim = 0xFFFFFFFFu;

// Skips the ray's own triangle (its id), like the shader's exclusion by id.
void skip_own(const RTCFilterFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        if (RTCHitN_primID(args->hit, args->N, i) == RTCRayN_id(args->ray, args->N, i)) args->valid[i] = 0;
    }
}

template <int N, typename Packet, typename Occluded>
void trace_packets_of(RTCScene scene, const std::vector<ShadowRay>& rays, const std::vector<int>& prim_of,
                      std::vector<uint8_t>& blocked, Occluded occluded) {
    const std::size_t packets = (rays.size() + N - 1) / N;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packets, 16), [&](const tbb::blocked_range<std::size_t>& range) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (std::size_t p = range.begin(); p != range.end(); ++p) {
            alignas(64) Packet ray{};
            alignas(64) int valid[N];
            for (int k = 0; k < N; ++k) {
                const std::size_t i = p * N + static_cast<std::size_t>(k);
                valid[k] = i < rays.size() ? -1 : 0;
                if (!valid[k]) continue;
                const ShadowRay& s = rays[i];
                ray.org_x[k] = s.origin.x;
                ray.org_y[k] = s.origin.y;
                ray.org_z[k] = s.origin.z;
                ray.dir_x[k] = s.dir.x;
                ray.dir_y[k] = s.dir.y;
                ray.dir_z[k] = s.dir.z;
                ray.tnear[k] = 0.0f;
                ray.tfar[k] = s.t_max;
                ray.mask[k] = 0xFFFFFFFFu;
                ray.id[k] = s.exclude >= 0 && prim_of[static_cast<std::size_t>(s.exclude)] >= 0
                                ? static_cast<unsigned>(prim_of[static_cast<std::size_t>(s.exclude)])
                                : kNoPrim;
            }
            occluded(valid, scene, &ctx, &ray);
            for (int k = 0; k < N; ++k)
                if (valid[k]) blocked[p * N + static_cast<std::size_t>(k)] = ray.tfar[k] < 0.0f ? 1 : 0;
        }
    });
}

}  // namespace

struct EmbreeAnchor::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<int> prim_of;  // scene triangle id -> Embree primitive id (-1: not a caster)
    double build_s = 0.0, last_s = 0.0;
    int threads = 1;
    // Every TBB loop of the process on `threads` threads while the anchor lives.
    std::unique_ptr<tbb::global_control> limit;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

EmbreeAnchor::EmbreeAnchor(const SceneGeometry& g, int threads) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.threads = std::max(threads, 1);
    m.limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(m.threads));
    m.device = rtcNewDevice(("threads=" + std::to_string(m.threads)).c_str());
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

int EmbreeAnchor::threads() const { return impl_->threads; }

std::vector<uint8_t> EmbreeAnchor::trace_packets(const std::vector<ShadowRay>& rays, int width) {
    Impl& m = *impl_;
    std::vector<uint8_t> blocked(rays.size(), 0);
    const auto a = std::chrono::steady_clock::now();
    switch (width) {
        case 4: trace_packets_of<4, RTCRay4>(m.scene, rays, m.prim_of, blocked, rtcOccluded4); break;
        case 8: trace_packets_of<8, RTCRay8>(m.scene, rays, m.prim_of, blocked, rtcOccluded8); break;
        case 16: trace_packets_of<16, RTCRay16>(m.scene, rays, m.prim_of, blocked, rtcOccluded16); break;
        default: throw std::invalid_argument("Embree packets are 4, 8 or 16 rays wide");
    }
    m.last_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    return blocked;
}

std::vector<uint8_t> EmbreeAnchor::trace(const std::vector<ShadowRay>& rays) {
    Impl& m = *impl_;
    std::vector<uint8_t> blocked(rays.size(), 0);
    const auto a = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<std::size_t>& range) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const ShadowRay& s = rays[i];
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
            ray.id = s.exclude >= 0 && m.prim_of[static_cast<std::size_t>(s.exclude)] >= 0
                         ? static_cast<unsigned>(m.prim_of[static_cast<std::size_t>(s.exclude)])
                         : kNoPrim;
            rtcOccluded1(m.scene, &ctx, &ray);
            blocked[i] = ray.tfar < 0.0f ? 1 : 0;
        }
    });
    m.last_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    return blocked;
}

}  // namespace gridshadow::bench
