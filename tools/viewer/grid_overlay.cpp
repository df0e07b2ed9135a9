#include "grid_overlay.hpp"

#include <glad/gl.h>

#include <cstddef>

#include "display_colors.hpp"

namespace gridshadow::viewer {
namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_clip_from_world;
out vec4 v_color;
void main() {
    gl_Position = u_clip_from_world * vec4(a_position, 1.0);
    v_color = a_color;
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

std::size_t lattice_lines(glm::ivec3 r) {
    const auto x = static_cast<std::size_t>(r.x), y = static_cast<std::size_t>(r.y),
               z = static_cast<std::size_t>(r.z);
    return (y + 1) * (z + 1) + (x + 1) * (z + 1) + (x + 1) * (y + 1);
}

void add_line(std::vector<LineVertex>& out, glm::vec3 a, glm::vec3 b, glm::vec4 color) {
    out.push_back({a, color});
    out.push_back({b, color});
}

// Every cell edge of `level`: lines along each axis through all lattice points of the other two.
// Corners come from cell_min_corner, the expression the shader walks, so lines meet the cells
// the traversal sees.
void add_lattice(std::vector<LineVertex>& out, const GridLevel& level, glm::vec4 color) {
    const glm::ivec3 r = level.resolution;
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int i = 0; i <= r[u]; ++i)
            for (int j = 0; j <= r[v]; ++j) {
                glm::ivec3 a(0), b(0);
                a[u] = b[u] = i;
                a[v] = b[v] = j;
                b[axis] = r[axis];
                add_line(out, cell_min_corner(level, a), cell_min_corner(level, b), color);
            }
    }
}

void add_box(std::vector<LineVertex>& out, glm::vec3 lo, glm::vec3 hi, glm::vec4 color) {
    GridLevel one{lo, hi - lo, glm::ivec3(1)};
    add_lattice(out, one, color);  // a 1x1x1 lattice is the box's 12 edges
}

}  // namespace

GridLines build_grid_lines(const TwoLevelGrid& grid, std::size_t max_lines) {
    GridLines lines;
    std::vector<LineVertex>& v = lines.vertices;
    const GridLevel& coarse = grid.coarse;

    lines.coarse.first = v.size();
    const glm::vec4 coarse_color(kCoarseLineColor, kCoarseLineAlpha);
    if (lattice_lines(coarse.resolution) <= max_lines) {
        add_lattice(v, coarse, coarse_color);
    } else {
        lines.coarse_complete = false;
        add_box(v, coarse.origin, cell_min_corner(coarse, coarse.resolution), coarse_color);
    }
    lines.coarse.count = v.size() - lines.coarse.first;

    // Sub-grid boxes: the coarse cells that point at a sub-grid.
    lines.subgrid_boxes.first = v.size();
    const glm::vec4 box_color(kSubgridBoxColor, kSubgridBoxAlpha);
    const glm::ivec3 r = coarse.resolution;
    for (int z = 0; z < r.z; ++z)
        for (int y = 0; y < r.y; ++y)
            for (int x = 0; x < r.x; ++x) {
                const glm::ivec3 c(x, y, z);
                const CellRecord& cell = grid.cells[cell_linear_index(r, c)];
                if ((cell.count & kSubgridFlag) == 0) continue;
                add_box(v, cell_min_corner(coarse, c), cell_min_corner(coarse, c + 1), box_color);
            }
    lines.subgrid_boxes.count = v.size() - lines.subgrid_boxes.first;

    lines.fine.first = v.size();
    lines.subgrids = grid.subgrids.size();
    const glm::vec4 fine_color(kFineLineColor, kFineLineAlpha);
    std::size_t used = 0;
    for (const SubgridRecord& s : grid.subgrids) {
        const GridLevel level = subgrid_level(s);
        const std::size_t n = lattice_lines(level.resolution);
        if (used + n > max_lines) continue;
        add_lattice(v, level, fine_color);
        used += n;
        ++lines.subgrids_drawn;
    }
    lines.fine.count = v.size() - lines.fine.first;
    return lines;
}

GridOverlay::GridOverlay() {
    ProgramSources src;
    src.label = "viewer grid lines";
    src.vertex = {{"lines.vert", kVertex}};
    src.fragment = {{"lines.frag", kFragment}};
    program_ = ShaderProgram(src);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                          reinterpret_cast<const void*>(offsetof(LineVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                          reinterpret_cast<const void*>(offsetof(LineVertex, color)));
    glBindVertexArray(0);
}

GridOverlay::~GridOverlay() {
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
}

void GridOverlay::upload(const GridLines& lines) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.vertices.size() * sizeof(LineVertex)),
                 lines.vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    coarse_ = lines.coarse;
    boxes_ = lines.subgrid_boxes;
    fine_ = lines.fine;
}

void GridOverlay::draw(const glm::mat4& clip_from_world, const GridOverlayOptions& options,
                       glm::ivec2 viewport) const {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, viewport.x, viewport.y);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    program_.use();
    program_.set("u_clip_from_world", clip_from_world);
    glBindVertexArray(vao_);
    // Fine first, boxes last: the sub-grid boxes stay readable on top of their own lattices.
    auto draw_range = [](const LineRange& r) {
        if (r.count > 0)
            glDrawArrays(GL_LINES, static_cast<GLint>(r.first), static_cast<GLsizei>(r.count));
    };
    if (options.coarse) draw_range(coarse_);
    if (options.fine) draw_range(fine_);
    if (options.subgrid_boxes) draw_range(boxes_);
    glBindVertexArray(0);
    glDisable(GL_BLEND);
}

}  // namespace gridshadow::viewer
