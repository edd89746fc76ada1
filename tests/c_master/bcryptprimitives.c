/*
 * Test-only stand-in for Windows' bcryptprimitives.dll, which Debian 12's
 * wine 8 lacks. Rust's standard library (Windows 10 and later) imports
 * ProcessPrng from it for its random hash seeds; every Windows 10 and 11 has
 * the real one. The Windows test master runs under wine with this DLL beside
 * its exe; it is never part of the FMU.
 *
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll bcryptprimitives.c -ladvapi32
 */
#include <windows.h>
#include <ntsecapi.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x10000000 ? 0x10000000 : (ULONG)len;
        if (!RtlGenRandom(data, chunk)) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
