#pragma once
// All closures of docs/closures.md, pure header-only functions and model kernels (fluidbed::closures).
// Add simd.hpp to instantiate the kernels for SIMD blocks.
#include "fluidbed/closures/di_felice.hpp"
#include "fluidbed/closures/geometry.hpp"
#include "fluidbed/closures/gidaspow.hpp"
#include "fluidbed/closures/hoelzer_sommerfeld.hpp"
#include "fluidbed/closures/incidence.hpp"
#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/reynolds.hpp"
#include "fluidbed/closures/sanjeevi.hpp"
#include "fluidbed/closures/state.hpp"
#include "fluidbed/closures/zastawny.hpp"
