/* Test-only stand-in for Windows' bcryptprimitives.dll, which Debian's wine 8.0 lacks. Rust's
 * std on Windows imports ProcessPrng from it (for HashMap seeds); this forwards to RtlGenRandom
 * (advapi32's SystemFunction036). It is placed beside the test executable under wine only and
 * is never shipped in an FMU: real Windows has the system DLL. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
