// quadcheck core: the whole model. Header-only; no I/O, no dependencies.
#pragma once

#include "quadcheck/core/arith.hpp"
#include "quadcheck/core/float_bits.hpp"
#include "quadcheck/core/guards.hpp"
#include "quadcheck/core/invsqrt.hpp"
#include "quadcheck/core/kernel.hpp"
#include "quadcheck/core/layout.hpp"
#include "quadcheck/core/profile.hpp"
