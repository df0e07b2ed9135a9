#include "hud.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "cost_heatmap.hpp"
#include "display_colors.hpp"
#include "key_bindings.hpp"

namespace gridshadow::viewer {
namespace {

constexpr float kPanelWidth = 370.0f;
constexpr std::array<int, 5> kShadowmapSizes{512, 1024, 2048, 4096, 8192};

ImU32 to_imgui(glm::vec3 c) {
    return ImGui::GetColorU32(ImVec4(c.x, c.y, c.z, 1.0f));
}

std::string bytes_text(double bytes) {
    if (bytes >= 1024.0 * 1024.0) return fmt::format("{:.2f} MiB", bytes / (1024.0 * 1024.0));
    if (bytes >= 1024.0) return fmt::format("{:.1f} KiB", bytes / 1024.0);
    return fmt::format("{:.0f} B", bytes);
}

void text(const std::string& s) { ImGui::TextUnformatted(s.c_str()); }

// The count shown at ramp position t: the inverse of cost_to_ramp.
float ramp_to_cost(float t, const CostScale& scale) {
    const float m = std::max(scale.max, 1.0f);
    return scale.log ? std::exp(t * std::log(1.0f + m)) - 1.0f : t * m;
}

void heat_legend(const CostScale& scale) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x, h = 14.0f;
    constexpr int kSteps = 64;
    for (int i = 0; i < kSteps; ++i) {
        const float t0 = static_cast<float>(i) / kSteps, t1 = static_cast<float>(i + 1) / kSteps;
        draw->AddRectFilled(ImVec2(p.x + t0 * w, p.y), ImVec2(p.x + t1 * w + 1.0f, p.y + h),
                            to_imgui(heat_color(0.5f * (t0 + t1))));
    }
    ImGui::Dummy(ImVec2(w, h));
    const char* unit = scale.channel == CostChannel::cells ? "cells" : "triangles";
    text(fmt::format("0 {:>14.0f} {:>14.0f}+ {}", ramp_to_cost(0.5f, scale), scale.max, unit));
}

void mask_legend() {
    for (std::size_t i = 0; i < kMaskColors.size(); ++i) {
        ImDrawList* draw = ImGui::GetWindowDrawList();
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const float h = ImGui::GetTextLineHeight();
        draw->AddRectFilled(p, ImVec2(p.x + h, p.y + h), to_imgui(kMaskColors[i]));
        draw->AddRect(p, ImVec2(p.x + h, p.y + h), IM_COL32(128, 128, 128, 255));
        ImGui::Dummy(ImVec2(h, h));
        ImGui::SameLine();
        ImGui::TextUnformatted(kMaskLabels[i]);
        if (i % 2 == 0) ImGui::SameLine(kPanelWidth * 0.5f);
    }
}

void grid_statistics(const HudInfo& info) {
    if (!info.have_grid || info.stats == nullptr) {
        ImGui::TextDisabled("no grid yet");
        return;
    }
    const GridStats& s = *info.stats;
    const glm::ivec3 r = s.coarse_resolution;
    switch (info.key.kind) {
        case Method::twolevel: text(fmt::format("two-level grid, budget {}", info.key.budget)); break;
        case Method::uniform: text(fmt::format("uniform grid {}^3", info.key.uniform_resolution)); break;
        case Method::bvh: text("BVH (Embree SAH, spatial splits); the grid below is its single cell"); break;
        default: text("single cell (every caster per ray)"); break;
    }
    text(fmt::format("coarse {}x{}x{} = {} cells, {} sub-grids", r.x, r.y, r.z, s.coarse_cells, s.subgrids));
    text(fmt::format("voxels {} ({} fine), {} empty", s.voxels, s.fine_cells, s.empty_voxels));
    text(fmt::format("tris/voxel min {} mean {:.2f} max {} (all {:.2f})", s.tris_min, s.tris_mean,
                     s.tris_max, s.tris_mean_all));
    text(fmt::format("over budget {}, references {}", s.voxels_over_budget, s.references));
    text(fmt::format("grid {} + {} + {}", bytes_text(static_cast<double>(s.cells_bytes)),
                     bytes_text(static_cast<double>(s.subgrids_bytes)),
                     bytes_text(static_cast<double>(s.references_bytes))));
    text(fmt::format("textures {} in {} page(s); built in {:.2f} s",
                     bytes_text(static_cast<double>(info.texture_bytes)), info.texture_pages,
                     info.build_seconds));
}

}  // namespace

Hud::Hud(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini wherever the viewer happens to run
    // A drag that misses a widget should not carry the panel away.
    io.ConfigWindowsMoveFromTitleBarOnly = true;
    ImGui::StyleColorsDark();
    // Callbacks stay the app's: it forwards each event and then decides whether it is a gesture.
    if (!ImGui_ImplGlfw_InitForOpenGL(window, false)) {
        ImGui::DestroyContext();
        throw std::runtime_error("imgui: the GLFW backend failed to start");
    }
    // imgui's OpenGL 3 backend loads its own entry points (gl3w, through libGL); it runs beside
    // glad and saves/restores the GL state it touches.
    if (!ImGui_ImplOpenGL3_Init("#version 330")) {
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        throw std::runtime_error("imgui: the OpenGL 3 backend failed to load GL");
    }
}

Hud::~Hud() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

bool Hud::wants_mouse() { return ImGui::GetIO().WantCaptureMouse; }
bool Hud::wants_keyboard() { return ImGui::GetIO().WantCaptureKeyboard; }

HudActions Hud::draw(ViewSettings& settings, const HudInfo& info, glm::ivec2 viewport) {
    HudActions act;
    if (settings.budget != budget_seen_) budget_edit_ = static_cast<int>(budget_seen_ = settings.budget);
    if (settings.uniform_resolution != uniform_seen_) uniform_edit_ = uniform_seen_ = settings.uniform_resolution;
    if (settings.shadowmap_bias != bias_seen_) bias_edit_ = bias_seen_ = settings.shadowmap_bias;

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(kPanelWidth, 0.0f),
                                        ImVec2(kPanelWidth, static_cast<float>(viewport.y) - 16.0f));
    ImGui::Begin("gridshadow-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);

    text(fmt::format("{}: {} triangles, {} casters", info.input, info.triangles, info.casters));
    ImGui::TextWrapped("%s%s", info.gl_description.c_str(),
                       info.lp_threads.empty() ? "" : fmt::format(", LP_NUM_THREADS={}", info.lp_threads).c_str());
    text(fmt::format("{:.1f} fps ({:.0f} ms/frame), GPU {:.1f} ms", info.fps, info.frame_ms, info.gpu_ms));
    text(fmt::format("{} redraws, {} shadow frames ({})", info.frames_drawn, info.shadow_renders,
                     info.on_demand ? "on demand" : "continuous"));
    if (info.resume_passes > 0 || info.unfinished_pixels > 0)
        text(fmt::format("loop cap: {} resume passes, {} pixels unfinished", info.resume_passes, info.unfinished_pixels));
    if (info.unfinished_pixels > 0)
        ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "%u pixels unfinished: their walks were cut (code 3)",
                           info.unfinished_pixels);
    if (info.busy) {
        text(fmt::format("{}, {:.1f} s", info.job, info.job_seconds));
        ImGui::ProgressBar(static_cast<float>(info.progress), ImVec2(-1.0f, 0.0f));
    }
    const ImVec4 red(1.0f, 0.4f, 0.35f, 1.0f);
    if (!info.message.empty()) {
        if (info.message_is_error) ImGui::PushStyleColor(ImGuiCol_Text, red);
        ImGui::TextWrapped("%s", info.message.c_str());
        if (info.message_is_error) ImGui::PopStyleColor();
    }
    // Compile errors go first: they are what the person editing shaders is looking for.
    if (!info.shader_error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, red);
        ImGui::TextWrapped("%s", info.shader_error.c_str());
        ImGui::PopStyleColor();
    }

    if (ImGui::CollapsingHeader("Method", ImGuiTreeNodeFlags_DefaultOpen)) {
        static constexpr const char* names[] = {"twolevel", "uniform", "brute", "shadowmap", "bvh", "pcss"};
        int m = static_cast<int>(settings.method);
        if (ImGui::Combo("method (1-5)", &m, names, 6)) settings.method = static_cast<Method>(m);
        switch (settings.method) {
            case Method::twolevel:
                ImGui::SliderInt("budget", &budget_edit_, 1, 256, "%d", ImGuiSliderFlags_Logarithmic);
                if (ImGui::IsItemDeactivatedAfterEdit()) settings.budget = static_cast<uint32_t>(std::max(budget_edit_, 1));
                ImGui::SameLine();
                if (ImGui::Button("Rebuild")) settings.budget = static_cast<uint32_t>(std::max(budget_edit_, 1));
                break;
            case Method::uniform:
                ImGui::SliderInt("cells/axis", &uniform_edit_, 1, 128, "%d", ImGuiSliderFlags_Logarithmic);
                if (ImGui::IsItemDeactivatedAfterEdit()) settings.uniform_resolution = std::max(uniform_edit_, 1);
                ImGui::SameLine();
                if (ImGui::Button("Rebuild")) settings.uniform_resolution = std::max(uniform_edit_, 1);
                break;
            case Method::brute:
                ImGui::TextWrapped("every caster per ray: seconds per frame on a CPU renderer");
                break;
            case Method::bvh:
                ImGui::TextWrapped("the peer: a BVH walked with a stack, the same exact triangle test");
                break;
            case Method::shadowmap:
            case Method::pcss: {
                int index = 0;
                for (std::size_t i = 0; i < kShadowmapSizes.size(); ++i)
                    if (kShadowmapSizes[i] == settings.shadowmap_size) index = static_cast<int>(i);
                static constexpr const char* sizes[] = {"512", "1024", "2048", "4096", "8192"};
                if (ImGui::Combo("map size", &index, sizes, 5)) settings.shadowmap_size = kShadowmapSizes[static_cast<std::size_t>(index)];
                ImGui::SliderFloat("bias", &bias_edit_, 1e-5f, 0.05f, "%.5f", ImGuiSliderFlags_Logarithmic);
                if (ImGui::IsItemDeactivatedAfterEdit()) settings.shadowmap_bias = bias_edit_;
                break;
            }
        }
        ImGui::TextDisabled("sliders apply on release");
    }

    if (ImGui::CollapsingHeader("Grid", ImGuiTreeNodeFlags_DefaultOpen)) grid_statistics(info);

    if (ImGui::CollapsingHeader("Light and camera", ImGuiTreeNodeFlags_DefaultOpen)) {
        const glm::vec3 v = info.light.value;
        text(fmt::format("{} ({:.3f}, {:.3f}, {:.3f})", info.light.directional ? "sun towards" : "point at", v.x, v.y, v.z));
        // The light's shape and size; an area light's image converges while nothing changes.
        static constexpr const char* shapes[] = {"point", "sphere", "rect"};
        int shape = settings.light_shape == LightShape::sphere ? 1 : (settings.light_shape == LightShape::rect ? 2 : 0);
        if (ImGui::Combo("shape", &shape, shapes, 3))
            settings.light_shape = shape == 1 ? LightShape::sphere : (shape == 2 ? LightShape::rect : LightShape::point);
        if (info.light.is_area()) {
            ImGui::SliderFloat(info.light.directional ? "angle (rad)" : "size (of diagonal)", &settings.light_size, 0.002f, 0.2f,
                               "%.3f", ImGuiSliderFlags_Logarithmic);
            ImGui::SliderInt("samples / frame", &settings.samples, 1, 64);
            text(fmt::format("{} light: {}", light_shape_name(info.light),
                             info.light.shape == LightShape::rect
                                 ? fmt::format("{:.3f} x {:.3f}", glm::length(info.light.edge_u), glm::length(info.light.edge_v))
                                 : fmt::format("radius {:.4f}", info.light.radius)));
            ImGui::ProgressBar(static_cast<float>(info.accumulated_samples) / kMaxAccumulatedSamples, ImVec2(-1, 0),
                               fmt::format("{} of {} samples", info.accumulated_samples, kMaxAccumulatedSamples).c_str());
        }
        if (info.light_rig != nullptr)
            text(fmt::format("azimuth {:.1f}, elevation {:.1f}, distance {:.3f}", info.light_rig->azimuth_deg(),
                             info.light_rig->elevation_deg(), info.light_rig->distance()));
        bool directional = info.light.directional;
        if (ImGui::Checkbox("directional (sun)", &directional)) {
            act.directional_changed = true;
            act.directional = directional;
        }
        ImGui::SameLine();
        if (ImGui::Button("reset (L)")) act.reset_light = true;
        const Camera& c = info.camera;
        text(fmt::format("camera at ({:.2f}, {:.2f}, {:.2f})", c.eye.x, c.eye.y, c.eye.z));
        text(fmt::format("looking at ({:.2f}, {:.2f}, {:.2f})", c.target.x, c.target.y, c.target.z));
        if (ImGui::Button("frame scene (F)")) act.frame_scene = true;
    }

    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
        int mode = static_cast<int>(settings.display);
        ImGui::RadioButton("image", &mode, 0);
        ImGui::SameLine();
        ImGui::RadioButton("shadow mask (M)", &mode, 1);
        ImGui::SameLine();
        ImGui::RadioButton("cost (C)", &mode, 2);
        settings.display = static_cast<DisplayMode>(mode);
        if (settings.display == DisplayMode::mask) mask_legend();
        if (settings.display == DisplayMode::cost) {
            int ch = static_cast<int>(settings.cost.channel);
            ImGui::RadioButton("cells visited", &ch, 0);
            ImGui::SameLine();
            ImGui::RadioButton("triangles tested", &ch, 1);
            settings.cost.channel = static_cast<CostChannel>(ch);
            ImGui::SliderFloat("scale max", &settings.cost.max, 1.0f, 4096.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
            ImGui::SameLine();
            ImGui::Checkbox("log", &settings.cost.log);
            heat_legend(settings.cost);
        }
        static constexpr std::array<float, 4> scales{1.0f, 0.5f, 1.0f / 3.0f, 0.25f};
        static constexpr std::array<const char*, 4> scale_names{"full", "1/2", "1/3", "1/4"};
        const std::string preview = fmt::format("{:.2f} of the window", settings.render_scale);
        if (ImGui::BeginCombo("traced resolution", preview.c_str())) {
            for (std::size_t i = 0; i < scales.size(); ++i)
                if (ImGui::Selectable(scale_names[i], std::abs(scales[i] - settings.render_scale) < 1e-3f))
                    settings.render_scale = scales[i];
            ImGui::EndCombo();
        }
        ImGui::Checkbox("grid wireframe (G)", &settings.grid_overlay);
        if (settings.grid_overlay) {
            ImGui::Checkbox("coarse", &settings.grid.coarse);
            ImGui::SameLine();
            ImGui::Checkbox("sub-grid boxes", &settings.grid.subgrid_boxes);
            ImGui::SameLine();
            ImGui::Checkbox("fine cells", &settings.grid.fine);
            ImGui::SliderInt("max lines/level", &settings.grid.max_lines, 1000, 1000000, "%d", ImGuiSliderFlags_Logarithmic);
            if (ImGui::IsItemDeactivatedAfterEdit()) act.grid_lines_changed = true;
            if (info.lines != nullptr)
                text(fmt::format("fine lattices of {} of {} sub-grids{}", info.lines->subgrids_drawn, info.lines->subgrids,
                                 info.lines->coarse_complete ? "" : "; coarse: outline only"));
        }
    }

    if (ImGui::CollapsingHeader("Shaders", ImGuiTreeNodeFlags_DefaultOpen)) {
        text(fmt::format("running: {}", info.shader_source));
        ImGui::TextWrapped("R reloads from %s", info.shader_dir.c_str());
        if (ImGui::Button("reload (R)")) act.reload_shaders = true;
        if (!info.shader_error.empty()) {
            ImGui::SameLine();
            ImGui::TextColored(red, "last reload failed (error above)");
        }
    }

    if (ImGui::CollapsingHeader("Keys")) {
        for (const KeyBinding& k : key_bindings()) {
            ImGui::TextColored(ImVec4(0.6f, 0.8f, 1.0f, 1.0f), "%s", k.keys);
            ImGui::SameLine(150.0f);
            ImGui::TextWrapped("%s", k.action);
        }
    }
    if (ImGui::Button("screenshot (P)")) act.screenshot = true;
    ImGui::SameLine();
    ImGui::TextDisabled("H hides this panel");
    ImGui::End();

    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    return act;
}

}  // namespace gridshadow::viewer
