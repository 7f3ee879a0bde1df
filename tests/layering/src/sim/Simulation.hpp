#pragma once
// Fixture: the engine including kernels and config, as it may.
#include "config/Params.hpp"
#include "core/Box.hpp"
#include "sim/../run/Run.hpp"
