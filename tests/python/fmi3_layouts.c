/* The FMI 3.0 layouts crates/fmi3-sys/src/lib.rs writes out by hand (and asserts), checked
   against the standard's own headers as fmpy ships them. Compiles only if they agree;
   prints the sizes for the test to compare with what the Rust crate assumes. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include "fmi3Functions.h"

_Static_assert(sizeof(fmi3Boolean) == 1, "fmi3Boolean is one byte (taken as u8)");
_Static_assert(sizeof(fmi3Clock) == 1, "fmi3Clock is one byte (taken as u8)");
_Static_assert(sizeof(fmi3ValueReference) == 4, "fmi3ValueReference is u32");
_Static_assert(sizeof(fmi3Status) == sizeof(int), "fmi3Status is a C int");
_Static_assert(sizeof(fmi3DependencyKind) == sizeof(int), "fmi3DependencyKind is a C int");
_Static_assert(sizeof(fmi3IntervalQualifier) == sizeof(int), "fmi3IntervalQualifier is a C int");
_Static_assert(sizeof(fmi3Instance) == sizeof(void *), "fmi3Instance is a pointer");
_Static_assert(sizeof(fmi3Float32) == 4 && sizeof(fmi3Float64) == 8, "IEEE floats");
_Static_assert(sizeof(fmi3Int64) == 8 && sizeof(fmi3UInt16) == 2 && sizeof(fmi3Byte) == 1, "fixed-width ints");
_Static_assert(fmi3OK == 0 && fmi3Warning == 1 && fmi3Discard == 2 && fmi3Error == 3 && fmi3Fatal == 4, "status values");
_Static_assert(fmi3Independent == 0 && fmi3Dependent == 5, "dependency kinds");
_Static_assert(fmi3IntervalNotYetKnown == 0 && fmi3IntervalChanged == 2, "interval qualifiers");

int main(void) {
    if (strcmp(fmi3Version, "3.0") != 0) {
        return 1;
    }
    printf("bool %zu vr %zu status %zu version %s\n", sizeof(fmi3Boolean), sizeof(fmi3ValueReference),
           sizeof(fmi3Status), fmi3Version);
    return 0;
}
