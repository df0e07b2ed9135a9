#!/bin/sh
# layering.sh SRC [FILE LAYER]...: the runtime's layers include only downwards (docs/design.md §1).
# base (files, errors) <- format (the grid's data) <- trace (the CPU mirror, the packing) <- render
# (the passes, the renderers, the include), and gl (contexts, programs, framebuffers) beside them
# on base alone: gl includes nothing of format, trace or render, and no public header above its
# own. Every quoted include of runtime/ and include/gridshadow/ must name a header of a layer its
# file may use; one line per offence, exit 1. Extra FILE LAYER pairs are checked as if FILE were
# in LAYER (the check's bite).
set -u
src=$1
shift
allowed() {  # the layers a file of layer $1 may include
    case $1 in
        base) echo "base" ;;
        format) echo "base format" ;;
        trace) echo "base format trace" ;;
        gl) echo "base gl" ;;
        render) echo "base format trace gl render" ;;
    esac
}
public_layer() {  # the layer a public header belongs to
    case $1 in
        error.hpp | config.hpp | proc_address.hpp) echo base ;;
        view.hpp) echo format ;;
        shadow_grid.hpp) echo trace ;;
        gl_context.hpp) echo gl ;;
        gpu_grid.hpp | render_settings.hpp | shadow_mask.hpp | shadow_renderer.hpp) echo render ;;
        *) echo none ;;  # build.hpp (the preprocessor, CGAL), gridshadow.hpp (everything)
    esac
}
internal_layer() {  # the layer of a quoted header, by the folder that holds it
    for il in base format trace gl render; do
        [ -f "$src/runtime/$il/$1" ] && { echo "$il"; return; }
    done
    case $1 in embedded_shaders.hpp) echo render ;; *) echo none ;; esac  # generated for gridshadow_runtime
}
status=0
check() {  # check PATH LAYER
    ok_layers=$(allowed "$2")
    for h in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$1"); do
        hl=$(internal_layer "$h")
        case " $ok_layers " in *" $hl "*) ;; *) echo "$1 ($2): includes \"$h\" (${hl})"; status=1 ;; esac
    done
    for h in $(sed -n 's/^#include <gridshadow\/\([^>]*\)>.*/\1/p' "$1"); do
        hl=$(public_layer "$h")
        case " $ok_layers " in *" $hl "*) ;; *) echo "$1 ($2): includes <gridshadow/$h> (${hl})"; status=1 ;; esac
    done
}
for l in base format trace gl render; do
    for f in "$src"/runtime/$l/*.hpp "$src"/runtime/$l/*.cpp; do [ -f "$f" ] && check "$f" "$l"; done
done
for f in "$src"/include/gridshadow/*.hpp; do
    l=$(public_layer "$(basename "$f")")
    [ "$l" = none ] || check "$f" "$l"
done
while [ $# -ge 2 ]; do
    check "$1" "$2"
    shift 2
done
[ $status = 0 ] && echo "every runtime layer includes only the layers below it"
exit $status
