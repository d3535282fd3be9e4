// The device under test: the kernel `dma_master_test` transcribed VERBATIM
// from the appendix "Ray-Quadratic Intersection HLS Code" of the paper
// "Accelerating Quadratic-Based Ray Casting Using an FPGA" (its appendix).
//
// Reassembly, the only edits made (everything below this comment is the
// listing, character for character, apart from the whitespace noted):
//  1. The PDF extraction split the first for-loop body over three code
//     blocks. Block 1 ended after `float i = buff[22 + mult];` with two lines
//     "    }" and "}" (text lines 897-898) that the extractor added to close
//     the block: they are removed. Without them the loop is closed by the
//     "    }" after the `else { ... }` of block 3 (text line 967) and the
//     function by the final "}" (text line 1014), which is the only brace
//     structure that compiles and matches the prose.
//  2. Block 2 (text lines 904-958, `float j = ...` to the `if (t0 > 0.0008)`
//     block) lost its indentation in extraction; each of its non-empty lines
//     is indented by 8 spaces to the loop-body level. Block 3 (lines 964-1014)
//     is kept as printed. The code-fence lines and blank lines between the
//     blocks are dropped.
// Nothing else is changed: in particular `long i = * ( long * ) &y;` keeps
// its undefined behaviour (an 8-byte read of a 4-byte float on LP64).
//
// Build notes (see hw/CMakeLists.txt): compiled -O0 -ffp-contract=off as
// Vitis HLS C simulation compiles it, never with sanitizers (AddressSanitizer
// reports the stack-buffer-overflow READ of size 8 in calcInvSqRoot, which is
// the expected UB). The symbol names are changed per build with -D macros so
#include <stdio.h>
#include <string.h>
#include <math.h>

#define MAX_QUAD 50

float calcInvSqRoot( float n ) {

    const float threehalfs = 1.5F;
    float y = n;

    long i = * ( long * ) &y;

    i = 0x5f3759df - ( i >> 1 );
    y = * ( float * ) &i;

    y = y * ( threehalfs - ( (n * 0.5F) * y * y ) );

    return y;
}

void dma_master_test(volatile float *arr, int num_quads){
    #pragma HLS INTERFACE m_axi port=arr depth=514 offset=slave
    #pragma HLS INTERFACE s_axilite port=num_quads
    #pragma HLS INTERFACE s_axilite port=return

    float buff[(MAX_QUAD * 10) + 14];
    float t_finals[MAX_QUAD] = { 0.0 };

    memcpy(buff, (const float*)arr, ((MAX_QUAD * 10) + 14)*sizeof(float));

    float px = buff[8];
    float py = buff[9];
    float pz = buff[10];
    float dx = buff[11];
    float dy = buff[12];
    float dz = buff[13];

    int x;

    for (x = 0; x < num_quads; x++) {
        #pragma HLS PIPELINE II=1
        #pragma HLS LOOP_TRIPCOUNT min=1 max=MAX_QUAD
        int mult = x * 10;
        float a = buff[14 + mult];
        float b = buff[15 + mult];
        float c = buff[16 + mult];
        float d = buff[17 + mult];
        float e = buff[18 + mult];
        float f = buff[19 + mult];
        float g = buff[20 + mult];
        float h = buff[21 + mult];
        float i = buff[22 + mult];

        float j = buff[23 + mult];

        float A = (a * dx * dx) +
                    (2 * b * dx * dy) +
                    (2 * c * dx * dz) +
                    (e * dy * dy) +
                    (2 * f * dy * dz) +
                    (h * dz * dz);

        float B = 2 * (
                    (a * px * dx) +
                    (b * (px * dy + dx * py)) +
                    (c * (px * dz + dx * pz)) +
                    (d * dx) +
                    (e * py * dy) +
                    (f * (py * dz + dy * pz)) +
                    (g * dy) +
                    (h * pz * dz) +
                    (i * dz)
                );

        float C = (a * px * px) +
                    (2 * b * px * py) +
                    (2 * c * px * pz) +
                    (2 * d * px) +
                    (e * py * py) +
                    (2 * f * py * pz) +
                    (2 * g * py) +
                    (h * pz * pz) +
                    (2 * i * pz) +
                    (j);

        if (A == 0) {
            continue;
        }

        float disc = (B * B) - (4 * A * C);

        if (disc < 0) {
            continue;
        }

        float ds = sqrt(disc);

        float t0 = (-B - ds) / (2 * A);
        float t1 = (-B + ds) / (2 * A);

        if (t1 < 0.0008) {
            continue;
        }

        if (t0 > 0.0008) {
            t_finals[x] = t0;
            continue;
        }

        else {
            t_finals[x] = t1;
            continue;
        }
    }

    int success_index = -1;
    float t_final = 1000000.1;

    for (x = 0; x < num_quads; x++) {
        #pragma HLS LOOP_TRIPCOUNT min=0 max=MAX_QUAD
        if (t_finals[x] < t_final && t_finals[x] != 0) {
            t_final = t_finals[x];
            success_index = x;
        }
    }

    if (success_index >= 0) {
        int mult = success_index * 10;
        float pox = (px + t_final * dx);
        float poy = (py + t_final * dy);
        float poz = (pz + t_final * dz);

        float n_x = (buff[14 + mult] * pox + buff[15 + mult] * poy + buff[16 + mult]
                     * poz + buff[17 + mult]);
        float n_y = (buff[15 + mult] * pox + buff[18 + mult] * poy + buff[19 + mult]
                     * poz + buff[20 + mult]);
        float n_z = (buff[16 + mult] * pox + buff[19 + mult] * poy + buff[21 + mult]
                     * poz + buff[22 + mult]);

        float mod = calcInvSqRoot((n_x * n_x) + (n_y * n_y) + (n_z * n_z));

        buff[0] = t_final;

        buff[1] = pox;
        buff[2] = poy;
        buff[3] = poz;

        buff[4] = n_x * mod;
        buff[5] = n_y * mod;
        buff[6] = n_z * mod;
        buff[7] = success_index;

    }
    else {
        buff[0] = -1;
    }

    memcpy((float *)arr, buff, 8*sizeof(float)); // copies the answers into "out_buff" *only*
    return;
}
