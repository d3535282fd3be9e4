# ClusterFuzzLite / OSS-Fuzz build image (docs/fuzzing.md, "Scale-out").
# UNCONFIRMED: docker does not run on the development machine; build.sh itself
# is tested there with the OSS-Fuzz variables set (ctest fuzz_ossfuzz_build).
FROM gcr.io/oss-fuzz-base/base-builder
# The libraries quadcheck's fuzz targets use are header-only or C (Boost,
# GLM, nlohmann-json, CLI11, GMP, MPFR), so they link with the image's
# clang and libc++; CMake >= 3.25 comes from pip (the image's is older).
RUN apt-get update && apt-get install -y --no-install-recommends \
      ninja-build pkg-config libboost-dev libgmp-dev libmpfr-dev libglm-dev \
      nlohmann-json3-dev libcli11-dev libgtest-dev zip && \
    pip3 install --no-cache-dir 'cmake>=3.25'
COPY . $SRC/quadcheck
WORKDIR $SRC/quadcheck
COPY .clusterfuzzlite/build.sh $SRC/build.sh
