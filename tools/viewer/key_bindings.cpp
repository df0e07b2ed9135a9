#include "key_bindings.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace gridshadow::viewer {

std::span<const KeyBinding> key_bindings() {
    static constexpr std::array<KeyBinding, 19> table{{
        {"left drag", "orbit the camera"},
        {"middle drag, shift+left drag", "pan the camera"},
        {"wheel", "zoom"},
        {"right drag", "move the light (azimuth, elevation)"},
        {"arrow keys", "move the light: left/right azimuth, up/down elevation"},
        {"page up / page down", "light closer / farther"},
        {"F", "frame the scene (reset the camera)"},
        {"L", "reset the light"},
        {"1 2 3 4 5", "method: twolevel, uniform, brute, shadowmap, bvh"},
        {"G", "toggle the grid wireframe (coarse, sub-grids, fine cells)"},
        {"S", "shading: smooth / flat (the shadows stay the same)"},
        {"C", "toggle the traversal-cost heatmap"},
        {"M", "toggle the raw shadow mask"},
        {"R", "reload the shaders from disk (errors shown in the HUD)"},
        {"P", "save a screenshot (gridshadow-view-N.png)"},
        {"H", "hide / show the HUD"},
        {"Esc, Q", "quit"},
        {"drop a file", "load that mesh, scene or .gsg"},
        {"(idle)", "nothing is redrawn until something changes"},
    }};
    return table;
}

std::string key_bindings_text() {
    std::size_t width = 0;
    for (const KeyBinding& k : key_bindings()) width = std::max(width, std::strlen(k.keys));
    std::string text;
    for (const KeyBinding& k : key_bindings()) {
        text += "  ";
        text += k.keys;
        text.append(width + 2 - std::strlen(k.keys), ' ');
        text += k.action;
        text += '\n';
    }
    return text;
}

}  // namespace gridshadow::viewer
