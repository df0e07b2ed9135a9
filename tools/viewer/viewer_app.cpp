#include "viewer_app.hpp"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "screenshot.hpp"

namespace gridshadow::viewer {
namespace {

// Grids above this many bytes are not kept for switching back: they would double the memory.
constexpr std::size_t kMaxCachedGridBytes = std::size_t{64} << 20;
// A resize re-creates the renderer only once the size has been still this long (seconds); until
// then the last image is stretched.
constexpr double kResizeSettle = 0.2;
constexpr glm::vec3 kBackground{0.16f, 0.18f, 0.22f};

bool is_gsg(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".gsg";
}

// Whether a display server could be reachable at all; GLFW's own failure then explains more.
bool display_variable_set() {
    for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
        const char* v = std::getenv(name);
        if (v != nullptr && *v != '\0') return true;
    }
    return false;
}

std::string one_line(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

}  // namespace

int run_viewer(const ViewerOptions& options) {
    constexpr const char* kOffscreen = "render offscreen with gridshadow-render INPUT -o OUT.png instead";
    if (!display_variable_set()) {
        std::cerr << "error: gridshadow-view needs a display and DISPLAY is not set; " << kOffscreen << "\n";
        return 1;
    }
    std::unique_ptr<ViewerApp> app;
    try {
        app = std::make_unique<ViewerApp>(options);
    } catch (const std::exception& e) {
        std::cerr << "error: " << one_line(e.what()) << "; " << kOffscreen << "\n";
        return 1;
    }
    return app->run();
}

ViewerApp::ViewerApp(const ViewerOptions& options)
    : options_(options), settings_(options.settings), job_([] { glfwPostEmptyEvent(); }) {
    ContextOptions co;
    co.backend = Backend::glfw;
    co.width = options.width;
    co.height = options.height;
    co.title = fmt::format("gridshadow-view: {}", options.input.filename().string());
    context_ = create_context(co);
    window_ = context_->window();
    // Scripted runs measure frames, so no vsync; interactive ones need not draw faster than the
    // screen (and usually draw only on demand anyway).
    glfwSwapInterval(options.frames > 0 || options.continuous ? 0 : 1);
    glfwGetFramebufferSize(window_, &framebuffer_size_.x, &framebuffer_size_.y);
    hud_ = std::make_unique<Hud>(window_);
    display_ = std::make_unique<ImageDisplay>();
    overlay_ = std::make_unique<GridOverlay>();
    install_callbacks();
    start_load(options.input);
}

ViewerApp::~ViewerApp() {
    // GL objects go while the context still exists (members die in reverse order anyway; this
    // makes it explicit for the renderer, which references scene_).
    renderer_.reset();
}

void ViewerApp::report(std::string message, bool error) {
    message_ = one_line(std::move(message));
    message_is_error_ = error;
    // --json keeps stdout to the one JSON object.
    (error || options_.json ? std::cerr : std::cout) << (error ? "error: " : "gridshadow-view: ") << message_
                                                     << std::endl;
    request_redraw();
}

void ViewerApp::start_load(const std::filesystem::path& path) {
    GridRequest r;
    r.method = settings_.method;
    r.uniform_resolution = settings_.uniform_resolution;
    r.file = options_.file;
    // The first input obeys --budget; later drops keep a .gsg's own grid, else use the HUD's.
    if (first_scene_) r.budget = options_.budget;
    else if (!is_gsg(path)) r.budget = settings_.budget;
    job_.start_load(path, r);
    request_redraw();
}

float ViewerApp::image_aspect() const {
    const RendererConfig c = renderer_ ? renderer_config_ : wanted_config();
    return static_cast<float>(std::max(c.width, 1)) / static_cast<float>(std::max(c.height, 1));
}

float ViewerApp::scene_radius() const {
    // As the renderer computes it, so near and far enclose the same scene.
    return std::max(0.5f * scene_bounds_.diagonal(), 1e-6f) +
           glm::length(camera_.camera().target - scene_bounds_.center());
}

void ViewerApp::frame_scene() {
    if (!scene_) return;
    camera_.frame(scene_->grid.caster_bounds(), image_aspect());
    view_changed();
}

void ViewerApp::reset_light() {
    if (!scene_) return;
    light_.reset(scene_->grid.caster_bounds());
    view_changed();
}

void ViewerApp::set_grid(const ShadowGrid& grid, const GridKey& key, const GridStats& stats) {
    scene_->grid = grid;
    grid_key_ = key;
    grid_stats_ = stats;
    build_seconds_ = grid.build_seconds();
    ++grid_generation_;
    lines_dirty_ = true;
    // A cached grid holds its own copy of the scene's triangles and caster flags too.
    if (stats.cells_bytes + stats.subgrids_bytes + stats.references_bytes +
            grid.triangle_count() * (sizeof(Triangle) + 1) <=
        kMaxCachedGridBytes)
        grid_cache_.insert_or_assign(key, CachedGrid{grid, stats});
    request_redraw();
}

void ViewerApp::poll_job() {
    if (!job_.finished()) return;
    SceneJobResult r = job_.take_result();
    if (!r.error.empty()) {
        report(r.is_load ? fmt::format("{}: {}", r.input.string(), r.error) : r.error, true);
        if (options_.frames > 0) {
            exit_status_ = 1;
            quit_ = true;
        }
        // A failed rebuild must not be retried forever: fall back to the grid we have.
        if (!r.is_load && scene_) {
            if (grid_key_.kind != Method::brute) settings_.method = grid_key_.kind;
            else if (settings_.method != Method::shadowmap) settings_.method = Method::brute;
            if (grid_key_.kind == Method::twolevel) settings_.budget = grid_key_.budget;
            if (grid_key_.kind == Method::uniform) settings_.uniform_resolution = grid_key_.uniform_resolution;
        }
        return;
    }
    if (r.is_load) {
        renderer_.reset();  // it references the scene about to be replaced
        failed_config_.reset();
        scene_ = std::move(r.prepared);
        scene_path_ = r.input;
        scene_bounds_ = scene_->grid.bounds();
        casters_ = scene_->grid.caster_count();
        grid_cache_.clear();
        set_grid(scene_->grid, r.key, r.stats);
        if (r.key.kind == Method::twolevel) settings_.budget = r.key.budget;
        camera_.frame(scene_->grid.caster_bounds(), image_aspect());
        if (first_scene_ && options_.light) light_.set(*options_.light, scene_->grid.caster_bounds().center());
        else light_.reset(scene_->grid.caster_bounds());
        first_scene_ = false;
        glfwSetWindowTitle(window_, fmt::format("gridshadow-view: {}", scene_path_.filename().string()).c_str());
        report(fmt::format("loaded {}: {} triangles, grid in {:.2f} s", scene_path_.filename().string(),
                           scene_->grid.triangle_count(), build_seconds_),
               false);
    } else if (scene_) {
        set_grid(r.prepared->grid, r.key, r.stats);
    }
    view_changed();
}

void ViewerApp::sync_grid() {
    if (job_.running()) return;
    if (pending_load_) {
        const std::filesystem::path p = *pending_load_;
        pending_load_.reset();
        start_load(p);
        return;
    }
    if (!scene_) return;
    const GridKey want = grid_key(settings_.method, settings_.budget, settings_.uniform_resolution);
    if (want == grid_key_) return;
    if (auto it = grid_cache_.find(want); it != grid_cache_.end()) {
        const CachedGrid c = it->second;
        set_grid(c.grid, want, c.stats);
        return;
    }
    job_.start_rebuild(*scene_, want);
    request_redraw();
}

ViewerApp::RendererConfig ViewerApp::wanted_config() const {
    RendererConfig c;
    c.method = settings_.method;
    const bool resizing = resize_time_ >= 0.0 && glfwGetTime() - resize_time_ < kResizeSettle;
    if (renderer_ && resizing) {
        c.width = renderer_config_.width;
        c.height = renderer_config_.height;
    } else {
        const float k = std::clamp(settings_.render_scale, 0.05f, 1.0f);
        c.width = std::max(1, static_cast<int>(std::lround(static_cast<float>(framebuffer_size_.x) * k)));
        c.height = std::max(1, static_cast<int>(std::lround(static_cast<float>(framebuffer_size_.y) * k)));
        if (framebuffer_size_.x < 1 || framebuffer_size_.y < 1) c.width = c.height = 0;
    }
    c.shadowmap_size = settings_.shadowmap_size;
    c.shadowmap_bias = settings_.shadowmap_bias;
    c.cost_counters = settings_.display == DisplayMode::cost;
    c.shading = settings_.shading;
    c.shader_dir = active_shader_dir_;
    c.area = current_light().is_area();
    c.samples = c.area ? std::clamp(settings_.samples, 1, 64) : 1;
    // A shadow map has no area light's samples but PCSS's: the method follows the light.
    if (c.area && c.method == Method::shadowmap) c.method = Method::pcss;
    if (!c.area && c.method == Method::pcss) c.method = Method::shadowmap;
    return c;
}

void ViewerApp::sync_renderer() {
    if (!scene_) return;
    RendererConfig want = wanted_config();
    if (want.width < 1 || want.height < 1) return;  // minimised
    // The method's grid must be there first; until then the old renderer keeps drawing.
    if (grid_key(want.method, settings_.budget, settings_.uniform_resolution) != grid_key_) return;
    const bool reload = reload_requested_;
    reload_requested_ = false;
    if (reload) want.shader_dir = options_.shader_dir;
    if (!reload && renderer_ && want == renderer_config_ && renderer_grid_generation_ == grid_generation_) return;
    if (!reload && failed_config_ && want == *failed_config_ && failed_grid_generation_ == grid_generation_) return;

    RenderSettings rs;
    rs.width = want.width;
    rs.height = want.height;
    rs.camera = camera_.camera();
    rs.light = current_light();
    rs.samples = want.samples;
    rs.method = want.method;
    rs.shadowmap_size = want.shadowmap_size;
    rs.shadowmap_bias = want.shadowmap_bias;
    rs.walk.counters = want.cost_counters;
    rs.shading = want.shading;
    rs.shader_dir = want.shader_dir;
    try {
        auto fresh = std::make_unique<ShadowRenderer>(scene_->grid, GetProcAddress{}, rs);
        renderer_ = std::move(fresh);
        renderer_config_ = want;
        renderer_grid_generation_ = grid_generation_;
        failed_config_.reset();
        if (reload) {
            active_shader_dir_ = want.shader_dir;
            shader_error_.clear();
            report(fmt::format("shaders reloaded from {}", want.shader_dir->string()), false);
        }
    } catch (const std::exception& e) {
        // The old renderer (if any) stays: a broken shader edit must not take the picture away.
        if (reload) {
            shader_error_ = e.what();
            std::cerr << "error: shader reload from " << want.shader_dir->string() << " failed:\n"
                      << shader_error_ << std::endl;
            message_ = fmt::format("shader reload from {} failed; still running the previous shaders",
                                   want.shader_dir->string());
            message_is_error_ = true;
        } else {
            failed_config_ = want;
            failed_grid_generation_ = grid_generation_;
            report(fmt::format("cannot create the renderer: {}", e.what()), true);
            if (options_.frames > 0) {
                exit_status_ = 1;
                quit_ = true;
            }
        }
    }
    view_changed();
}

bool ViewerApp::settled() const {
    if (!scene_ || !renderer_ || job_.running() || pending_load_ || reload_requested_) return false;
    if (grid_key(settings_.method, settings_.budget, settings_.uniform_resolution) != grid_key_) return false;
    RendererConfig want = wanted_config();
    return want == renderer_config_ && renderer_grid_generation_ == grid_generation_;
}

Light ViewerApp::current_light() const {
    const float diagonal = scene_ ? scene_->grid.caster_bounds().diagonal() : 1.0f;
    return light_.light(settings_.light_shape, settings_.light_size, diagonal);
}

HudInfo ViewerApp::hud_info() const {
    HudInfo h;
    if (scene_) {
        h.input = scene_path_.filename().string();
        h.triangles = scene_->grid.triangle_count();
        h.casters = casters_;
        h.have_grid = true;
        h.key = grid_key_;
        h.stats = &grid_stats_;
        h.build_seconds = build_seconds_;
    } else {
        h.input = options_.input.filename().string();
    }
    h.gl_description = context_->description();
    if (const char* t = std::getenv("LP_NUM_THREADS")) h.lp_threads = t;
    h.fps = frame_ms_ > 0.0 ? 1000.0 / frame_ms_ : 0.0;
    h.frame_ms = frame_ms_;
    h.gpu_ms = gpu_ms_;
    h.frames_drawn = frames_drawn_;
    h.shadow_renders = shadow_renders_;
    if (renderer_) {
        h.unfinished_pixels = renderer_->last_unfinished_pixels();
        h.resume_passes = renderer_->last_resume_passes();
    }
    h.on_demand = !options_.continuous && options_.frames == 0;
    h.busy = job_.running();
    h.progress = job_.progress();
    h.job = job_.description();
    h.job_seconds = job_.elapsed_seconds();
    if (renderer_) {
        h.texture_pages = renderer_->texture_pages();
        h.texture_bytes = renderer_->texture_bytes();
    }
    h.lines = settings_.grid_overlay ? &grid_lines_ : nullptr;
    h.light = current_light();
    h.accumulated_samples = renderer_config_.area ? accumulated_samples_ : 0;
    h.light_rig = &light_;
    h.camera = camera_.camera();
    h.shader_source = active_shader_dir_ ? active_shader_dir_->string() : "embedded copies";
    h.shader_dir = options_.shader_dir.string();
    h.shader_error = shader_error_;
    h.message = message_;
    h.message_is_error = message_is_error_;
    return h;
}

void ViewerApp::apply(const HudActions& a) {
    if (a.reload_shaders) reload_requested_ = true;
    if (a.frame_scene) frame_scene();
    if (a.reset_light) reset_light();
    if (a.screenshot) screenshot_requested_ = true;
    if (a.grid_lines_changed) lines_dirty_ = true;
    if (a.directional_changed) {
        light_.set_directional(a.directional);
        view_changed();
    }
    if (a.reload_shaders || a.screenshot || a.grid_lines_changed) request_redraw();
}

void ViewerApp::save_numbered_screenshot() {
    std::filesystem::path p;
    for (int n = 1;; ++n) {
        p = fmt::format("gridshadow-view-{}.png", n);
        if (!std::filesystem::exists(p)) break;
    }
    try {
        save_screenshot(p, framebuffer_size_);
        report(fmt::format("saved {}", std::filesystem::absolute(p).string()), false);
    } catch (const std::exception& e) {
        report(e.what(), true);
    }
}

void ViewerApp::draw_frame(bool scripted_screenshot) {
    const double start = glfwGetTime();
    const Light light = current_light();
    const auto same = [](const Light& a, const Light& b) {
        return a.directional == b.directional && a.value == b.value && a.shape == b.shape && a.radius == b.radius &&
               a.edge_u == b.edge_u && a.edge_v == b.edge_v;
    };
    if (!same(light, last_light_)) view_dirty_ = true;  // any change of the light restarts the image
    const bool traced = renderer_ && (view_dirty_ || accumulating()) && light.is_area() == renderer_config_.area;
    if (traced) {
        if (view_dirty_) accumulated_samples_ = 0;
        renderer_->set_view(camera_.camera(), light);
        last_light_ = light;
        if (renderer_config_.area) renderer_->set_first_sample(accumulated_samples_);
        gpu_ms_ = renderer_->render();
        if (renderer_config_.area) {
            if (!accumulator_) accumulator_ = std::make_unique<Accumulator>();
            if (accumulated_samples_ == 0) accumulator_->restart();
            accumulator_->add(renderer_->color_texture(), renderer_config_.width, renderer_config_.height);
            accumulated_samples_ += renderer_config_.samples;
        }
        ++shadow_renders_;
        view_dirty_ = false;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, framebuffer_size_.x, framebuffer_size_.y);
    glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (renderer_) {
        const bool accumulated = renderer_config_.area && accumulator_ && accumulator_->frames() > 0;
        const FrameTextures t{accumulated ? accumulator_->texture() : renderer_->color_texture(), renderer_->shadow_texture(),
                              renderer_->cost_texture()};
        display_->draw(t, settings_.display, settings_.cost, framebuffer_size_);
        if (settings_.grid_overlay) {
            if (lines_dirty_) {
                grid_lines_ = build_grid_lines(scene_->gs().grid, static_cast<std::size_t>(std::max(settings_.grid.max_lines, 1)));
                overlay_->upload(grid_lines_);
                lines_dirty_ = false;
            }
            overlay_->draw(camera_.camera().clip_from_world(image_aspect(), scene_radius()), settings_.grid,
                           framebuffer_size_);
        }
    }
    if (settings_.hud) {
        const ViewSettings before = settings_;
        apply(hud_->draw(settings_, hud_info(), framebuffer_size_));
        if (!(settings_ == before)) request_redraw();
    }
    if (scripted_screenshot && !options_.screenshot.empty()) save_screenshot(options_.screenshot, framebuffer_size_);
    if (screenshot_requested_) {
        screenshot_requested_ = false;
        save_numbered_screenshot();
    }
    context_->swap_buffers();

    // The rate of frames that trace, as fast as they come when the view keeps changing; redraws
    // for the HUD alone would flatter it, and intervals would count idle time.
    if (traced) frame_ms_ = 1000.0 * (glfwGetTime() - start);
    ++frames_drawn_;
    if (redraw_frames_ > 0) --redraw_frames_;
}

void ViewerApp::wait_for_events() {
    if (options_.frames > 0 || options_.continuous || redraw_frames_ > 0 || accumulating()) {
        glfwPollEvents();
    } else if (job_.running() || (resize_time_ >= 0.0 && glfwGetTime() - resize_time_ < kResizeSettle + 0.05)) {
        // Progress and a settling resize need a look now and then, input or not.
        glfwWaitEventsTimeout(0.1);
        request_redraw(1);
    } else {
        glfwWaitEvents();  // render on demand: sleep until input, a resize or a finished job
    }
}

void ViewerApp::scripted_step() {
    if (!settled()) return;
    const bool last = scripted_frame_ == options_.frames - 1;
    if (scripted_frame_ > 0) {
        camera_.orbit(options_.orbit_degrees, 0.0f);
        light_.advance(options_.light_degrees);
    }
    // Every scripted frame traces: that is what its fps measures. An area light's still frames
    // trace too, each taking the next samples: its image accumulates.
    const bool still = scripted_frame_ == 0 || (options_.orbit_degrees == 0.0f && options_.light_degrees == 0.0f);
    if (!(still && accumulating() && scripted_frame_ > 0)) view_dirty_ = true;
    draw_frame(last);
    scripted_gpu_ms_.push_back(gpu_ms_);
    const double now = glfwGetTime();
    if (scripted_frame_ == 0) scripted_t0_ = now;
    scripted_t1_ = now;
    if (scripted_frame_ == 0 && options_.reload) reload_requested_ = true;
    if (++scripted_frame_ >= options_.frames) quit_ = true;
}

void ViewerApp::print_scripted_summary() const {
    const int n = static_cast<int>(scripted_gpu_ms_.size());
    // The first frame pays for shader compilation and first use; time the ones after it.
    const double seconds = scripted_t1_ - scripted_t0_;
    const double fps = n > 1 && seconds > 0.0 ? (n - 1) / seconds : 0.0;
    std::vector<double> sorted(scripted_gpu_ms_.begin() + std::min(n, 1), scripted_gpu_ms_.end());
    if (sorted.empty()) sorted = scripted_gpu_ms_;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    const char* threads = std::getenv("LP_NUM_THREADS");
    if (options_.json) {
        nlohmann::json j;
        j["input"] = scene_path_.string();
        j["method"] = std::string(method_name(renderer_config_.method));
        j["width"] = framebuffer_size_.x;
        j["height"] = framebuffer_size_.y;
        j["frames"] = n;
        j["seconds"] = seconds;
        j["fps"] = fps;
        j["gpu_ms_median"] = median;
        j["gpu_ms_samples"] = scripted_gpu_ms_;
        j["shadow_renders"] = shadow_renders_;
        j["light"] = light_shape_name(current_light());
        j["accumulated_samples"] = renderer_config_.area ? accumulated_samples_ : 0;
        j["unfinished_pixels"] = renderer_ ? renderer_->last_unfinished_pixels() : 0u;
        j["renderer"] = context_->description();
        j["lp_num_threads"] = threads ? threads : "";
        j["screenshot"] = options_.screenshot.string();
        std::cout << j.dump(2) << std::endl;
    } else {
        std::cout << fmt::format("gridshadow-view: {} frames {}x{} {}: {:.2f} fps over the last {}, GPU {:.1f} ms "
                                 "median; {}\n",
                                 n, framebuffer_size_.x, framebuffer_size_.y, method_name(renderer_config_.method),
                                 fps, std::max(n - 1, 0), median, context_->description())
                  << std::flush;
    }
}

int ViewerApp::run() {
    try {
        while (!quit_ && !glfwWindowShouldClose(window_)) {
            wait_for_events();
            poll_job();
            sync_grid();
            sync_renderer();
            if (quit_) break;
            if (framebuffer_size_.x < 1 || framebuffer_size_.y < 1) continue;
            if (options_.frames > 0) {
                // Until the scene is ready, keep the window alive with the progress showing.
                if (!settled()) {
                    if (redraw_frames_ > 0 || job_.running()) draw_frame(false);
                    glfwWaitEventsTimeout(0.05);
                    continue;
                }
                scripted_step();
            } else if (options_.continuous || redraw_frames_ > 0) {
                if (options_.continuous) view_dirty_ = true;
                draw_frame(false);
            }
        }
        if (options_.frames > 0 && exit_status_ == 0) print_scripted_summary();
    } catch (const std::exception& e) {
        std::cerr << "error: " << one_line(e.what()) << std::endl;
        exit_status_ = 1;
    }
    if (job_.running() && !job_.finished()) {
        // A build cannot be interrupted; closing the window must not wait for it.
        std::cout.flush();
        std::cerr.flush();
        std::quick_exit(exit_status_);
    }
    return exit_status_;
}

}  // namespace gridshadow::viewer
