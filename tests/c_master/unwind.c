/*
 * Loads the test-only unwind probe DLL (tests/unwind_probe) and calls
 * probe_unwind(DEPTH): prints "unwind: caught, N guards dropped" and exits 0
 * when the panic was caught with every frame's guard dropped.
 *
 *   unwind PROBE_DLL DEPTH
 */
#include <stdio.h>
#include <stdlib.h>
#include <windows.h>

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: unwind PROBE_DLL DEPTH\n");
        return 2;
    }
    HMODULE lib = LoadLibraryA(argv[1]);
    if (!lib) {
        fprintf(stderr, "unwind: cannot load %s\n", argv[1]);
        return 1;
    }
    int (*probe)(int) = (int (*)(int))(INT_PTR)GetProcAddress(lib, "probe_unwind");
    if (!probe) {
        fprintf(stderr, "unwind: probe_unwind is not exported\n");
        return 1;
    }
    int depth = atoi(argv[2]);
    int dropped = probe(depth);
    printf("unwind: %s, %d guards dropped\n", dropped >= 0 ? "caught" : "not caught", dropped);
    FreeLibrary(lib);
    return dropped == depth ? 0 : 1;
}
