// runtime_consumer GRID.gsg: the runtime component alone: load a grid, ask the CPU walk, upload it
// into an offscreen context, generate the shader include and draw the library's own frame.
// Prints one line; exit 1 on error.
#include <cstdio>

#include <gridshadow/gridshadow.hpp>

#if GRIDSHADOW_HAS_PREPROCESS
#error "a runtime-only install has no preprocess component"
#endif

int main(int argc, char** argv) try {
    if (argc != 2) return 2;
    const gridshadow::ShadowGrid grid = gridshadow::ShadowGrid::load(argv[1]);
    const gridshadow::Bounds b = grid.caster_bounds();
    const glm::vec3 above = b.center() + glm::vec3(0.0f, 0.0f, 2.0f * (b.hi.z - b.lo.z));
    const bool blocked = grid.occluded(above, glm::vec3(0.0f, 0.0f, b.lo.z - above.z) * 2.0f, 1.0f, -1);
    const auto context = gridshadow::create_context({});
    const gridshadow::GpuGrid gpu(grid, [&](const char* name) { return context->proc_address(name); });
    // The library's own frame of the grid: some of its pixels are in shadow.
    gridshadow::RenderSettings rs;
    rs.width = rs.height = 128;
    rs.camera = gridshadow::frame_camera(b, 1.0f);
    rs.light = gridshadow::default_light(b);
    gridshadow::ShadowRenderer renderer(grid, {}, rs);
    (void)renderer.render();
    std::size_t shadowed = 0;
    for (const unsigned char code : renderer.read_back(false).shadow) shadowed += code == 1;
    std::printf("%zu triangles, a segment down through the middle %s, %zu bytes of GLSL, %zu bytes of textures, "
                "%zu of 128x128 pixels shadowed\n",
                grid.triangle_count(), blocked ? "blocked" : "clear", gpu.glsl().size(), gpu.gpu_bytes(), shadowed);
    return blocked && shadowed > 0 ? 0 : 1;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
