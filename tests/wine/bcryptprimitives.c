/* Test-only stand-in for Windows' bcryptprimitives.dll under Wine 8, which lacks
 * ProcessPrng: Rust's std imports it on Windows (10 and later ship it). Placed beside the
 * Windows test binaries by `cargo xtask test`; never shipped in an FMU. It fills the
 * buffer from RtlGenRandom (advapi32's SystemFunction036), which Wine has. */
#include <windows.h>
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);
BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
