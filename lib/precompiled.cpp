// The translation unit that builds the shared precompiled header (lib/CMakeLists.txt, CAMIMU_PCH).
