// The paper's listing (hw/kernel/dma_master_test.cpp, `long` read as `int`)
// compiled at -O2 for BM_Listing50 (bench/CMakeLists.txt).
#pragma once

void bench_listing_o2(volatile float* arr, int num_quads);
