// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Restart.hpp
/// What a restart continues: the checkpoint's run with the keys the input leaves out, the check
/// that the keys it gives match, and a damaged trajectory set aside.
#include <filesystem>
#include <string>

#include "config/Params.hpp"
#include "io/Checkpoint.hpp"

namespace shearjam {

/// The checkpoint's input must equal `params` except run.strain and run.checkpoint_strain;
/// throws InputError naming the first key that differs.
void requireSameInput(const Params& params, const std::string& checkpointInput,
                      const std::string& checkpointPath);

/// The run checkpoint `c` (at `path`) holds, continued with `requested`'s run length: keys
/// `requested` left out come from the checkpoint (each one a default changed since is told on
/// stderr); the keys it gives must match (requireSameInput).
Params continuedRun(const Params& requested, const Checkpoint& c, const std::string& path);

/// Renames `path` to NAME.damaged.h5 (or .damaged-2.h5, ... if taken); returns the new path.
std::filesystem::path setAside(const std::filesystem::path& path);

}  // namespace shearjam
