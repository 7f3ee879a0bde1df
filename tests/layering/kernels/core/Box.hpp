#pragma once
// Fixture of the layering check's own test (tests/CMakeLists.txt): a kernel reaching the engine,
// and a core/ kernel reaching up into physics/.
#include "KokkosCompat.hpp"
#include "core/Vec3.hpp"
#include "physics/Pair.hpp"
#include "sim/Simulation.hpp"
