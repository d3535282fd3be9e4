// Declarations of the two host builds of the paper's listing
// (hw/kernel/CMakeLists.txt). `arr` is the kernel's 514-word buffer: words
// 0-7 are written, all 514 are read.
#pragma once

void quadcheck_listing_lp64(volatile float* arr, int num_quads);
void quadcheck_listing_int32(volatile float* arr, int num_quads);
float quadcheck_listing_lp64_invsqrt(float n);
float quadcheck_listing_int32_invsqrt(float n);
