// The listing with `long` read as `int`: the `-Dlong=int` build.
//
// `-Dlong=int` on the command line also reaches the system headers the listing
// includes (it turns `unsigned long` size_t into `unsigned int` and
// `long double` into `int double`) and does not compile. So the headers the
// listing includes are included here first, with `long` intact; their include
// guards make the listing's own #includes no-ops; then `long` is defined as
// `int` for the listing's text alone. dma_master_test.cpp is not edited.
#include <stdio.h>
#include <string.h>
#include <math.h>

#define long int
#include "dma_master_test.cpp"
#undef long
