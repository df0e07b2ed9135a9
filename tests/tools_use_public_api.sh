#!/bin/sh
# tools_use_public_api.sh SRC [FILE...]: the tools named below are clients of the public API. Each
# file may include <gridshadow/...> headers, headers beside it or in tools/, and the file helpers
# every tool shares (atomic output files, PNG, the memory limit of --max-memory, InputError);
# the viewer's HUD also reads the grid's statistics. Any other quoted include is one of the
# library's internal headers: one line per offence, exit 1. Extra FILEs (paths) are checked too.
set -u
src=$1
shift
allowed="atomic_file.hpp image_io.hpp memory_limit.hpp error.hpp"
files="tools/gridshadow_render.cpp tools/render_inputs.hpp tools/render_inputs.cpp
       tools/viewer/main.cpp tools/viewer/viewer_app.hpp tools/viewer/viewer_app.cpp tools/viewer/scene_job.hpp
       tools/viewer/scene_job.cpp tools/viewer/view_settings.hpp tools/viewer/viewer_options.hpp
       tools/viewer/orbit_camera.hpp"
status=0
check() {  # check PATH ALLOWED...
    path=$1
    shift
    [ -f "$path" ] || { echo "$path: missing"; status=1; return; }
    dir=$(dirname "$path")
    for h in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$path"); do
        [ -f "$dir/$h" ] || [ -f "$src/tools/$h" ] && continue
        ok=0
        for a in "$@"; do [ "$h" = "$a" ] && ok=1; done
        [ $ok = 1 ] || { echo "$path: includes the library's internal header $h"; status=1; }
    done
}
for f in $files; do
    case $f in
        tools/viewer/*) check "$src/$f" $allowed grid_stats.hpp ;;
        *) check "$src/$f" $allowed ;;
    esac
done
for f in "$@"; do check "$f" $allowed; done
[ $status = 0 ] && echo "the tools include only the public API and their own headers"
exit $status
