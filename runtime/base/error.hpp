#pragma once
// InputError is public (<gridshadow/error.hpp>); the library's own code includes it from here.
#include <gridshadow/error.hpp>
