#pragma once
// Fixture of the layering check: physics/ may include core/.
#include "core/Box.hpp"
