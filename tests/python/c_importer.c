/* A minimal FMI 2.0 CS importer in C, compiled against the standard's headers (the copies
 * fmpy ships): it checks that the binary's ABI is the one fmi2FunctionTypes.h declares.
 * Usage: c_importer <binary.so> <guid> <steps> */
#include <dlfcn.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* The layout the Rust definitions in crates/fmi2-sys/src/lib.rs assume (and assert). */
_Static_assert(sizeof(fmi2Boolean) == 4, "fmi2Boolean is an int");
_Static_assert(sizeof(fmi2ValueReference) == 4, "fmi2ValueReference is unsigned int");
_Static_assert(sizeof(fmi2CallbackFunctions) == 40, "five pointers");
_Static_assert(offsetof(fmi2CallbackFunctions, logger) == 0, "logger first");
_Static_assert(offsetof(fmi2CallbackFunctions, allocateMemory) == 8, "");
_Static_assert(offsetof(fmi2CallbackFunctions, freeMemory) == 16, "");
_Static_assert(offsetof(fmi2CallbackFunctions, stepFinished) == 24, "");
_Static_assert(offsetof(fmi2CallbackFunctions, componentEnvironment) == 32, "");
_Static_assert(fmi2OK == 0 && fmi2Warning == 1 && fmi2Discard == 2 && fmi2Error == 3 && fmi2Fatal == 4 && fmi2Pending == 5, "");
_Static_assert(fmi2ModelExchange == 0 && fmi2CoSimulation == 1, "");
_Static_assert(fmi2DoStepStatus == 0 && fmi2PendingStatus == 1 && fmi2LastSuccessfulTime == 2 && fmi2Terminated == 3, "");
_Static_assert(fmi2True == 1 && fmi2False == 0, "");

static int errors_logged = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    char text[1024];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    if (status == fmi2Error) errors_logged++;
    if (env != (void *)0x1234) { fprintf(stderr, "componentEnvironment not passed back\n"); exit(3); }
    printf("log [%s] %s: %s\n", category, name, text);
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }
#define CHECK(call) do { fmi2Status s = (call); if (s != fmi2OK) { fprintf(stderr, "%s failed: %d\n", #call, s); return 1; } } while (0)

int main(int argc, char **argv) {
    if (argc != 4) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2GetVersion) LOAD(fmi2GetTypesPlatform) LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance)
    LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode)
    LOAD(fmi2DoStep) LOAD(fmi2GetReal) LOAD(fmi2Terminate) LOAD(fmi2GetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate) LOAD(fmi2GetRealStatus)

    if (strcmp(fmi2GetVersion(), fmi2Version) != 0) { fprintf(stderr, "version %s\n", fmi2GetVersion()); return 1; }
    if (strcmp(fmi2GetTypesPlatform(), fmi2TypesPlatform) != 0) return 1;

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, (void *)0x1234};
    fmi2Component c = fmi2Instantiate("c-importer", fmi2CoSimulation, argv[2], "file:///tmp", &callbacks, fmi2False, fmi2False);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(fmi2EnterInitializationMode(c));
    CHECK(fmi2ExitInitializationMode(c));
    int steps = atoi(argv[3]);
    double t = 0.0, h = 1e-3;
    for (int k = 0; k < steps; k++, t += h) CHECK(fmi2DoStep(c, t, h, fmi2True));
    /* an error must come back as fmi2Error with a message through the variadic logger */
    if (fmi2DoStep(c, t, -1.0, fmi2True) != fmi2Error || errors_logged != 1) { fprintf(stderr, "bad step accepted\n"); return 1; }
    fmi2Real last = 0.0;
    CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &last));
    fmi2FMUstate state = NULL;
    CHECK(fmi2GetFMUstate(c, &state));
    size_t size = 0;
    CHECK(fmi2SerializedFMUstateSize(c, state, &size));
    fmi2Byte *bytes = malloc(size);
    CHECK(fmi2SerializeFMUstate(c, state, bytes, size));
    CHECK(fmi2FreeFMUstate(c, &state));
    free(bytes);
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
    printf("ok t=%.6f state=%zu bytes\n", last, size);
    return 0;
}
