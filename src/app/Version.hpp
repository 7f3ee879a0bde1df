#pragma once
#include <string>

namespace shearjam {

/// Multi-line text for `shearjam --version`: our version, Kokkos version, execution spaces,
/// threads. Kokkos must be initialized.
std::string versionText();

}  // namespace shearjam
