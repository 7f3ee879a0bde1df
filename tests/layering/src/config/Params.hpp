#pragma once
// Fixture: config/ is built without Kokkos; a kernel header there points up.
#include "core/Box.hpp"
