#pragma once
// Camera, Light and Bounds are public (<gridshadow/view.hpp>); the library's own code includes them from here.
#include <gridshadow/view.hpp>
