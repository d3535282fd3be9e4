# bench/ - Google Benchmark programs.
