// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file State.hpp
/// What a velocity evaluation reads and a step advances.
#include "core/Box.hpp"
#include "neighbors/NeighborList.hpp"
#include "physics/Contacts.hpp"

namespace shearjam {

/// The box, the positions and the springs (entries of the neighbor list, its mirror shared).
/// The engine holds the live state and a trial's: a trial stage is built from the live state in
/// the trial's own buffers, and the step's accepted end is swapped in, so the live state is
/// never written by a trial and never restored.
struct State {
  Box box;
  Positions x;
  ContactHistory contacts;
};

}  // namespace shearjam
