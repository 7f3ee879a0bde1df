# Google Benchmark micro-benchmarks of each kernel (targets live in benchmarks, never in unit tests).
