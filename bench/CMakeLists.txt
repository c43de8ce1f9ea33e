# Google Benchmark programs (speed is measured here, never asserted in tests: docs/architecture.md, "Tests").
# Binaries go to build/bin; run e.g. build/bin/bench_kernel.
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(fab)
add_subdirectory(check)
add_subdirectory(print3d)
add_subdirectory(cli)
add_subdirectory(scan)
