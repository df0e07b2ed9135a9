// gridshadow-view: the interactive viewer of the ray-traced shadows (README, "gridshadow-view").
#include <variant>

#include "viewer_app.hpp"
#include "viewer_options.hpp"

int main(int argc, char** argv) {
    auto parsed = gridshadow::viewer::parse_viewer_options(argc, argv);
    if (const int* status = std::get_if<int>(&parsed)) return *status;
    return gridshadow::viewer::run_viewer(std::get<gridshadow::viewer::ViewerOptions>(parsed));
}
