#pragma once
// The grid as a wireframe over the image: the coarse lattice, the boxes of coarse cells that own
// a sub-grid, and the fine lattices inside them, drawn as GL lines with the camera's own
// clip_from_world so they sit exactly on the traced image.

#include <cstddef>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "grid.hpp"
#include "shader_program.hpp"

namespace gridshadow::viewer {

/// One end of a line segment (the vertex buffer's layout).
struct LineVertex {
    glm::vec3 position;  ///< bytes 0-11: world units
    glm::vec4 color;     ///< bytes 12-27: RGBA, straight alpha
};
static_assert(sizeof(LineVertex) == 28);

/// A contiguous range of line vertices (pairs) in GridLines::vertices.
struct LineRange {
    std::size_t first = 0;
    std::size_t count = 0;  ///< vertices, two per line
};

/// The wireframe of one grid, on the CPU.
struct GridLines {
    std::vector<LineVertex> vertices;
    LineRange coarse;         ///< the coarse lattice (or just its outer box when too dense)
    LineRange subgrid_boxes;  ///< 12 edges per coarse cell with a sub-grid
    LineRange fine;           ///< fine lattices of the sub-grids that fit the line limit
    bool coarse_complete = true;
    std::size_t subgrids = 0;
    std::size_t subgrids_drawn = 0;  ///< sub-grids whose fine lattice is in `fine`
};

/// Builds the wireframe of `grid`. Each lattice level holds at most `max_lines` lines: a coarse
/// lattice over it shows only its outer box, and sub-grids are taken in order, whole, while they
/// fit (a partly drawn sub-grid would look like a different grid).
[[nodiscard]] GridLines build_grid_lines(const TwoLevelGrid& grid, std::size_t max_lines);

/// Which parts of the wireframe to draw.
struct GridOverlayOptions {
    bool coarse = true;
    bool subgrid_boxes = true;
    bool fine = true;
    /// Per level; see build_grid_lines.
    int max_lines = 60000;
    bool operator==(const GridOverlayOptions&) const = default;
};

class GridOverlay {
public:
    /// Compiles the line program; needs a current context.
    GridOverlay();
    ~GridOverlay();
    GridOverlay(const GridOverlay&) = delete;
    GridOverlay& operator=(const GridOverlay&) = delete;

    /// Replaces the lines drawn.
    void upload(const GridLines& lines);
    /// Blends the selected parts over the default framebuffer, no depth test (the cells behind
    /// a surface matter as much as those in front).
    void draw(const glm::mat4& clip_from_world, const GridOverlayOptions& options,
              glm::ivec2 viewport) const;

private:
    ShaderProgram program_;
    unsigned vao_ = 0, vbo_ = 0;
    LineRange coarse_, boxes_, fine_;
};

}  // namespace gridshadow::viewer
