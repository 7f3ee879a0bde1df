#pragma once
// clang-format off
// Fixture: storage reaching its workflows (line 10), below lines that CMake lists could mistake.
inline int a[2] = {1, 2}; int b;
auto f = [&](int i) { return a[i]; };
// [ unbalanced
#include <vector>
#include "core/Box.hpp"
#include "sim/Simulation.hpp"
#include "run/Run.hpp"
