#pragma once
// Fixture of the layering check: a kernel header that includes nothing.
