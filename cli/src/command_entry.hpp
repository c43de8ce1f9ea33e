#pragma once
// How a command family exports its commands to `papercraft` (docs/architecture.md, "How
// commands load"). Each family (cli/CMakeLists.txt) is a shared module that main.cpp opens only
// when one of its commands runs, so `papercraft --help` or `info` never load VTK, Embree or the
// image libraries. A command is one unmangled entry taking its options struct; exceptions pass
// through it to main.cpp, which reports them as for a command linked in.

// Defines `int papercraft_command_NAME(const void* options)` calling RUN(*(const OPTIONS*)options).
#define PAPERCRAFT_COMMAND_ENTRY(NAME, OPTIONS, RUN)                                            \
  extern "C" __attribute__((visibility("default"))) int papercraft_command_##NAME(const void* options) { \
    return RUN(*static_cast<const OPTIONS*>(options));                                          \
  }
