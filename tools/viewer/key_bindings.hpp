#pragma once
// The viewer's keys and mouse gestures, listed once so that --help and the HUD never disagree.

#include <span>
#include <string>

namespace gridshadow::viewer {

/// One row of the key table: what to press and what it does.
struct KeyBinding {
    const char* keys;
    const char* action;
};

/// Every key and mouse gesture the viewer reacts to, in the order the HUD lists them.
[[nodiscard]] std::span<const KeyBinding> key_bindings();

/// The key table as aligned text lines, for the --help footer.
[[nodiscard]] std::string key_bindings_text();

}  // namespace gridshadow::viewer
