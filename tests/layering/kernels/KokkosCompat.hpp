#pragma once
// Fixture of the layering check: the top of kernels/ (below every folder).
