# ClusterFuzzLite project (docs/fuzzing.md, "Scale-out"). UNCONFIRMED: not run
# here (no docker on the development machine).
language: c++
